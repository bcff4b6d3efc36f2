/* The image over CAN, in C: pack and check frames from the tables of the
 * generated image header (ttb_io.h, `ttb iomap --format c`). The rules are
 * those of sil/io/canmap.py: signals in bits 0..51 (Intel order, raw image
 * bits), a rolling counter in the 4 bits before the last byte, CRC-8 SAE J1850
 * in the last byte over the id (low, high byte) and the other data bytes
 * (frames of 8 bytes, classic CAN, or up to 64, CAN FD); a receiver accepts a frame whose CRC
 * holds and whose counter moved on by 1..7 (any, after an outage of more than
 * 7 cycles: it resynchronises), and calls a frame stale when it accepted none
 * within the frame's cycle.
 *
 * Between two cycles the bench may restart the PLC (after CANopen NMT): a
 * control frame (TTB_CAN_CONTROL_ID, 2 bytes: command, node id; node 0 = every
 * node) with TTB_CAN_CONTROL_WARM_RESTART restarts the PLC keeping its RETAIN
 * variables; the node answers with its boot-up message (TTB_CAN_BOOT_UP_ID, 1
 * byte 0) and sends every one of its frames in the next cycle, its counters
 * running on. The ids are fixed (sil/io/definition.py refuses frames on them).
 */
#ifndef TTB_CAN_H
#define TTB_CAN_H

#include <stddef.h>
#include <stdint.h>

#include "ttb_io.h"

#define TTB_CAN_MAX_FRAME_BYTES 64
#define TTB_CAN_MAX_COUNTER_DELTA 7u
#define TTB_CAN_CONTROL_ID 0x000u
#define TTB_CAN_CONTROL_BYTES 2
#define TTB_CAN_CONTROL_WARM_RESTART 0x81u /* CANopen NMT's "reset node" */
#define TTB_CAN_PLC_NODE_ID 1u
#define TTB_CAN_BOOT_UP_ID (0x700u + TTB_CAN_PLC_NODE_ID)
#define TTB_CAN_BOOT_UP_BYTES 1

enum ttb_can_verdict { TTB_CAN_ACCEPTED = 0, TTB_CAN_CORRUPT = 1, TTB_CAN_REPEATED = 2, TTB_CAN_OLD = 3 };

typedef struct ttb_can_monitor {
    int has_counter;
    uint8_t last_counter;
    uint32_t scans_since_accepted; /* cycles closed since a frame was accepted */
    int accepted_in_cycle;
    uint64_t verdicts[4];
} ttb_can_monitor_t;

typedef struct ttb_can_sender {
    uint8_t counter;
    int has_payload;
    uint8_t last_payload[TTB_CAN_MAX_FRAME_BYTES];
    uint32_t scans_since_sent;
} ttb_can_sender_t;

uint8_t ttb_can_crc8(const uint8_t *data, size_t bytes);
uint8_t ttb_can_frame_crc(uint16_t id, const uint8_t *data, unsigned length);
void ttb_can_payload(const ttb_can_frame_t *frame, const uint8_t *area, uint8_t *data);
void ttb_can_pack(const ttb_can_frame_t *frame, const uint8_t *area, uint8_t counter, uint8_t *data);
void ttb_can_unpack(const ttb_can_frame_t *frame, const uint8_t *data, uint8_t *area);
void ttb_can_apply_fault(const ttb_can_frame_t *frame, uint8_t *area);
void ttb_can_monitor_reset(ttb_can_monitor_t *monitor);
int ttb_can_receive(const ttb_can_frame_t *frame, ttb_can_monitor_t *monitor, const uint8_t *data, int length);
int ttb_can_end_cycle(const ttb_can_frame_t *frame, ttb_can_monitor_t *monitor);
void ttb_can_sender_reset(ttb_can_sender_t *sender);
/* after a restart of the node: due in the next cycle whatever its content, counter running on */
void ttb_can_sender_restart(ttb_can_sender_t *sender);
/* the command of a control frame for the PLC node; 0: not for it, or malformed */
unsigned ttb_can_control_command(const uint8_t *data, int length);
int ttb_can_due(const ttb_can_frame_t *frame, ttb_can_sender_t *sender, const uint8_t *area);
void ttb_can_send_pack(const ttb_can_frame_t *frame, ttb_can_sender_t *sender, const uint8_t *area, uint8_t *data);
void ttb_can_write_comm_status(uint8_t *input_area, uint64_t stale_bits);

#endif
