/* The C frame codec, reachable from Python (linked into the rig's client
 * library), so tests can hold the soft-PLC's CAN node to the same frames as
 * sil/io/canmap.py and the DBC, also where no SocketCAN interface exists. */
#include "ttb_can.h"

int32_t ttb_can_probe_frame_count(void) { return TTB_CAN_FRAME_COUNT; }

int32_t ttb_can_probe_frame_id(int32_t index) { return ttb_can_frames[index].id; }

int32_t ttb_can_probe_frame_length(int32_t index) { return ttb_can_frames[index].length; }

void ttb_can_probe_pack(int32_t index, const uint8_t *area, int32_t counter, uint8_t *data) {
    ttb_can_pack(&ttb_can_frames[index], area, (uint8_t)counter, data);
}

void ttb_can_probe_unpack(int32_t index, const uint8_t *data, uint8_t *area) {
    ttb_can_unpack(&ttb_can_frames[index], data, area);
}

int32_t ttb_can_probe_crc(int32_t id, const uint8_t *data, int32_t length) {
    return ttb_can_frame_crc((uint16_t)id, data, (unsigned)length);
}

/* feed frames to a monitor of frame `index`; returns the verdict */
static ttb_can_monitor_t probe_monitor;

void ttb_can_probe_monitor_reset(void) { ttb_can_monitor_reset(&probe_monitor); }

int32_t ttb_can_probe_receive(int32_t index, const uint8_t *data, int32_t length) {
    return ttb_can_receive(&ttb_can_frames[index], &probe_monitor, data, length);
}

int32_t ttb_can_probe_end_cycle(int32_t index) { return ttb_can_end_cycle(&ttb_can_frames[index], &probe_monitor); }

/* the node's side of a warm restart: the control frame's command, and a sender after a restart */
int32_t ttb_can_probe_control_command(const uint8_t *data, int32_t length) {
    return (int32_t)ttb_can_control_command(data, length);
}

int32_t ttb_can_probe_ids(int32_t which) {
    return which == 0 ? (int32_t)TTB_CAN_CONTROL_ID : which == 1 ? (int32_t)TTB_CAN_BOOT_UP_ID
                                                                 : (int32_t)TTB_CAN_CONTROL_WARM_RESTART;
}

/* send frame `index` once, restart its sender, and say whether it is due again with the same area */
int32_t ttb_can_probe_due_after_restart(int32_t index, const uint8_t *area, int32_t restart) {
    ttb_can_sender_t sender;
    uint8_t data[TTB_CAN_MAX_FRAME_BYTES];
    ttb_can_sender_reset(&sender);
    ttb_can_send_pack(&ttb_can_frames[index], &sender, area, data);
    if (restart) {
        ttb_can_sender_restart(&sender);
    }
    return ttb_can_due(&ttb_can_frames[index], &sender, area);
}

int32_t ttb_can_probe_counter_after_restart(int32_t index, const uint8_t *area) {
    ttb_can_sender_t sender;
    uint8_t data[TTB_CAN_MAX_FRAME_BYTES];
    ttb_can_sender_reset(&sender);
    ttb_can_send_pack(&ttb_can_frames[index], &sender, area, data);
    ttb_can_sender_restart(&sender);
    ttb_can_send_pack(&ttb_can_frames[index], &sender, area, data);
    return sender.counter;
}
