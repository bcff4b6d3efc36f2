/* The PLC's CAN node on SocketCAN: the soft-PLC itself talks to the bench.
 *
 * Frames of the bench are checked and unpacked into the input image as they
 * come; on SYNC the node closes the cycle (a bench frame not accepted in it
 * is stale: its comm-status bit is set and its signals keep or substitute
 * their values), runs one scan and sends the PLC's frames that are due (the
 * slower ones first, so the bench knows the cycle is complete when the last
 * cyclic frame has arrived). A control frame of the bench between two
 * cycles restarts the PLC keeping its RETAIN variables (ttb_warm_restart) and
 * is answered with the boot-up message; the node's input image and frame
 * checks run on, and every PLC frame is sent in the next cycle. Linux only:
 * elsewhere it says so and fails.
 */
#define _GNU_SOURCE
#include "ttb_plc.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "ttb_can.h"

#if defined(__linux__)
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#define IDLE_POLL_US 100000 /* look for the owner this often while the bus is quiet */

static int open_socket(const char *interface, char *error, size_t error_bytes) {
    struct ifreq request;
    struct sockaddr_can address;
    struct timeval timeout = {0, IDLE_POLL_US};
    int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        snprintf(error, error_bytes, "cannot open a CAN socket: %s", strerror(errno));
        return -1;
    }
    memset(&request, 0, sizeof request);
    snprintf(request.ifr_name, sizeof request.ifr_name, "%s", interface);
    if (ioctl(fd, SIOCGIFINDEX, &request) < 0) {
        snprintf(error, error_bytes, "no CAN interface %s: %s", interface, strerror(errno));
        close(fd);
        return -1;
    }
    memset(&address, 0, sizeof address);
    address.can_family = AF_CAN;
    address.can_ifindex = request.ifr_ifindex;
    if (bind(fd, (struct sockaddr *)&address, sizeof address) < 0) {
        snprintf(error, error_bytes, "cannot bind to %s: %s", interface, strerror(errno));
        close(fd);
        return -1;
    }
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
#if TTB_CAN_FD
    {
        int enable = 1;
        if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &enable, sizeof enable) != 0) {
            snprintf(error, error_bytes, "%s does not take CAN FD frames: %s", interface, strerror(errno));
            close(fd);
            return -1;
        }
    }
#endif
    return fd;
}

static int find_frame(uint32_t id, int sender) {
    int i;
    for (i = 0; i < TTB_CAN_FRAME_COUNT; i++) {
        if (ttb_can_frames[i].id == id && ttb_can_frames[i].sender == sender) {
            return i;
        }
    }
    return -1;
}

static int send_frame(int fd, uint16_t id, const uint8_t *data, unsigned length, char *error, size_t error_bytes) {
    struct canfd_frame frame;
    size_t bytes = length > CAN_MAX_DLEN ? CANFD_MTU : CAN_MTU;
    memset(&frame, 0, sizeof frame);
    frame.can_id = id;
    frame.len = (uint8_t)length;
    memcpy(frame.data, data, length);
    if (write(fd, &frame, bytes) != (ssize_t)bytes) {
        snprintf(error, error_bytes, "cannot send frame %#x: %s", id, strerror(errno));
        return -1;
    }
    return 0;
}

/* after SYNC: close the cycle, scan, answer */
static int cycle(int fd, const ttb_plc_t *plc, uint8_t *in, uint8_t *out, ttb_can_monitor_t *monitors,
                 ttb_can_sender_t *senders, char *error, size_t error_bytes) {
    uint64_t stale = 0;
    int i, pass;
    for (i = 0; i < TTB_CAN_FRAME_COUNT; i++) {
        const ttb_can_frame_t *frame = &ttb_can_frames[i];
        if (frame->sender == TTB_CAN_BENCH && ttb_can_end_cycle(frame, &monitors[i])) {
            stale |= 1ULL << frame->index;
            ttb_can_apply_fault(frame, in);
        }
    }
    ttb_can_write_comm_status(in, stale);
    plc->step(in, out);
    for (pass = 0; pass < 2; pass++) { /* pass 0: slower frames, pass 1: the cyclic ones */
        for (i = 0; i < TTB_CAN_FRAME_COUNT; i++) {
            const ttb_can_frame_t *frame = &ttb_can_frames[i];
            uint8_t data[TTB_CAN_MAX_FRAME_BYTES];
            if (frame->sender != TTB_CAN_PLC || (frame->cycle_scans <= 1) != (pass == 1)) {
                continue;
            }
            if (ttb_can_due(frame, &senders[i], out)) {
                ttb_can_send_pack(frame, &senders[i], out, data);
                if (send_frame(fd, frame->id, data, frame->length, error, error_bytes) != 0) {
                    return -1;
                }
            }
        }
    }
    return 0;
}

/* the bench's control frame: a warm restart of the PLC, answered with the boot-up message;
 * another command, or one for another node, is ignored (the bench's wait for a boot-up times out) */
static int control(int fd, const ttb_plc_t *plc, const uint8_t *data, int length, uint8_t *out,
                   ttb_can_sender_t *senders, char *error, size_t error_bytes) {
    static const uint8_t boot_up[TTB_CAN_BOOT_UP_BYTES] = {0};
    int i;
    if (ttb_can_control_command(data, length) != TTB_CAN_CONTROL_WARM_RESTART) {
        return 0;
    }
    plc->warm_restart();
    memset(out, 0, (size_t)plc->output_size());
    for (i = 0; i < TTB_CAN_FRAME_COUNT; i++) {
        ttb_can_sender_restart(&senders[i]);
    }
    return send_frame(fd, (uint16_t)TTB_CAN_BOOT_UP_ID, boot_up, TTB_CAN_BOOT_UP_BYTES, error, error_bytes);
}

int ttb_can_node_run(const ttb_plc_t *plc, const char *interface, int32_t owner_pid, volatile sig_atomic_t *stop,
                     char *error, size_t error_bytes) {
    ttb_can_monitor_t monitors[TTB_CAN_FRAME_COUNT > 0 ? TTB_CAN_FRAME_COUNT : 1];
    ttb_can_sender_t senders[TTB_CAN_FRAME_COUNT > 0 ? TTB_CAN_FRAME_COUNT : 1];
    uint8_t in[TTB_IO_INPUT_AREA > 0 ? TTB_IO_INPUT_AREA : 8], out[TTB_IO_OUTPUT_AREA > 0 ? TTB_IO_OUTPUT_AREA : 8];
    int fd, i;
    if ((int64_t)plc->layout_hash() != (int64_t)TTB_IO_LAYOUT_HASH) {
        snprintf(error, error_bytes, "the PLC library was built for another I/O layout (hash %#llx, this node "
                 "%#llx)", (unsigned long long)plc->layout_hash(), (unsigned long long)TTB_IO_LAYOUT_HASH);
        return 3;
    }
    if (plc->input_size() > (int32_t)sizeof in || plc->output_size() > (int32_t)sizeof out) {
        snprintf(error, error_bytes, "the PLC library's image areas exceed this node's");
        return 3;
    }
    fd = open_socket(interface, error, error_bytes);
    if (fd < 0) {
        return 4;
    }
    for (i = 0; i < TTB_CAN_FRAME_COUNT; i++) {
        ttb_can_monitor_reset(&monitors[i]);
        ttb_can_sender_reset(&senders[i]);
    }
    memset(in, 0, sizeof in);
    memset(out, 0, sizeof out);
    plc->init();
    printf("ready %s\n", interface);
    fflush(stdout);
    while (!*stop) {
        struct canfd_frame frame;
        ssize_t got = read(fd, &frame, sizeof frame);
        int index;
        if (got < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
                if (owner_pid > 0 && kill((pid_t)owner_pid, 0) != 0 && errno != EPERM) {
                    snprintf(error, error_bytes, "the rig (pid %d) is gone", (int)owner_pid);
                    close(fd);
                    return 4;
                }
                continue;
            }
            snprintf(error, error_bytes, "CAN read failed: %s", strerror(errno));
            close(fd);
            return 4;
        }
        if ((got != CAN_MTU && got != CANFD_MTU) || (frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG))) {
            continue;
        }
        if (frame.can_id == TTB_CAN_SYNC_ID) {
            if (cycle(fd, plc, in, out, monitors, senders, error, error_bytes) != 0) {
                close(fd);
                return 4;
            }
            continue;
        }
        if (frame.can_id == TTB_CAN_CONTROL_ID) {
            if (control(fd, plc, frame.data, frame.len, out, senders, error, error_bytes) != 0) {
                close(fd);
                return 4;
            }
            continue;
        }
        index = find_frame(frame.can_id, TTB_CAN_BENCH);
        if (index >= 0 && ttb_can_receive(&ttb_can_frames[index], &monitors[index], frame.data, frame.len) ==
                              TTB_CAN_ACCEPTED) {
            ttb_can_unpack(&ttb_can_frames[index], frame.data, in);
        }
    }
    close(fd);
    return 0;
}

#else

int ttb_can_node_run(const ttb_plc_t *plc, const char *interface, int32_t owner_pid, volatile sig_atomic_t *stop,
                     char *error, size_t error_bytes) {
    (void)plc;
    (void)owner_pid;
    (void)stop;
    snprintf(error, error_bytes, "the CAN node needs SocketCAN (Linux); %s is not available here", interface);
    return 4;
}

#endif
