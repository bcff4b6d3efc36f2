/* The image over CAN: frame codec and freshness checks. See ttb_can.h. */
#include "ttb_can.h"

#include <string.h>

#define TTB_CAN_COUNTER_MODULO 16u
#define TTB_CAN_NOTHING_YET 0x40000000u

uint8_t ttb_can_crc8(const uint8_t *data, size_t bytes) {
    uint8_t crc = 0xFF;
    size_t i;
    int bit;
    for (i = 0; i < bytes; i++) {
        crc ^= data[i];
        for (bit = 0; bit < 8; bit++) {
            crc = (uint8_t)((crc & 0x80u) ? ((unsigned)crc << 1) ^ 0x1Du : ((unsigned)crc << 1));
        }
    }
    return (uint8_t)(crc ^ 0xFFu);
}

static uint64_t read_le(const uint8_t *bytes, unsigned count) {
    uint64_t value = 0;
    unsigned i;
    for (i = 0; i < count; i++) {
        value |= (uint64_t)bytes[i] << (8u * i);
    }
    return value;
}

static void write_le(uint8_t *bytes, unsigned count, uint64_t value) {
    unsigned i;
    for (i = 0; i < count; i++) {
        bytes[i] = (uint8_t)(value >> (8u * i));
    }
}

/* Intel order: bit i of value lands on frame bit start + i (bit b of byte b / 8 ... LSB first) */
static void put_bits(uint8_t *data, unsigned start, unsigned bits, uint64_t value) {
    unsigned i;
    if (start % 8u == 0 && bits % 8u == 0) {
        write_le(data + start / 8u, bits / 8u, value);
        return;
    }
    for (i = 0; i < bits; i++) {
        unsigned position = start + i;
        uint8_t mask = (uint8_t)(1u << (position % 8u));
        if ((value >> i) & 1u) {
            data[position / 8u] |= mask;
        } else {
            data[position / 8u] &= (uint8_t)~mask;
        }
    }
}

static uint64_t get_bits(const uint8_t *data, unsigned start, unsigned bits) {
    uint64_t value = 0;
    unsigned i;
    if (start % 8u == 0 && bits % 8u == 0) {
        return read_le(data + start / 8u, bits / 8u);
    }
    for (i = 0; i < bits; i++) {
        unsigned position = start + i;
        value |= (uint64_t)((data[position / 8u] >> (position % 8u)) & 1u) << i;
    }
    return value;
}

static unsigned counter_bit(const ttb_can_frame_t *frame) { return 8u * frame->length - 12u; }

uint8_t ttb_can_frame_crc(uint16_t id, const uint8_t *data, unsigned length) {
    uint8_t buffer[2 + TTB_CAN_MAX_FRAME_BYTES];
    buffer[0] = (uint8_t)(id & 0xFFu);
    buffer[1] = (uint8_t)(id >> 8);
    memcpy(buffer + 2, data, length - 1u);
    return ttb_can_crc8(buffer, 1u + length);
}

void ttb_can_payload(const ttb_can_frame_t *frame, const uint8_t *area, uint8_t *data) {
    unsigned i;
    memset(data, 0, frame->length);
    for (i = 0; i < frame->signal_count; i++) {
        const ttb_can_signal_t *signal = &ttb_can_signals[frame->first_signal + i];
        uint64_t value = signal->bits == 1 ? (area[signal->offset] != 0) : read_le(area + signal->offset, signal->bytes);
        put_bits(data, signal->start_bit, signal->bits, value);
    }
}

void ttb_can_pack(const ttb_can_frame_t *frame, const uint8_t *area, uint8_t counter, uint8_t *data) {
    ttb_can_payload(frame, area, data);
    put_bits(data, counter_bit(frame), 4u, counter % TTB_CAN_COUNTER_MODULO);
    data[frame->length - 1u] = ttb_can_frame_crc(frame->id, data, frame->length);
}

void ttb_can_unpack(const ttb_can_frame_t *frame, const uint8_t *data, uint8_t *area) {
    unsigned i;
    for (i = 0; i < frame->signal_count; i++) {
        const ttb_can_signal_t *signal = &ttb_can_signals[frame->first_signal + i];
        uint64_t value = get_bits(data, signal->start_bit, signal->bits);
        if (signal->bits == 1) {
            area[signal->offset] = (uint8_t)value;
        } else {
            write_le(area + signal->offset, signal->bytes, value);
        }
    }
}

void ttb_can_apply_fault(const ttb_can_frame_t *frame, uint8_t *area) {
    unsigned i;
    for (i = 0; i < frame->signal_count; i++) {
        const ttb_can_signal_t *signal = &ttb_can_signals[frame->first_signal + i];
        if (signal->on_fault == TTB_ON_FAULT_VALUE) {
            memcpy(area + signal->offset, signal->fault_raw, signal->bytes);
        } else if (signal->on_fault == TTB_ON_FAULT_ZERO) {
            memset(area + signal->offset, 0, signal->bytes);
        }
    }
}

void ttb_can_monitor_reset(ttb_can_monitor_t *monitor) {
    memset(monitor, 0, sizeof *monitor);
    monitor->scans_since_accepted = TTB_CAN_NOTHING_YET;
}

int ttb_can_receive(const ttb_can_frame_t *frame, ttb_can_monitor_t *monitor, const uint8_t *data, int length) {
    int verdict = TTB_CAN_ACCEPTED;
    if (length != frame->length || data[length - 1] != ttb_can_frame_crc(frame->id, data, (unsigned)length)) {
        verdict = TTB_CAN_CORRUPT;
    } else {
        uint8_t counter = (uint8_t)get_bits(data, counter_bit(frame), 4u);
        /* after a gap longer than the counter can tell apart, the next good frame resynchronises */
        if (monitor->has_counter &&
            monitor->scans_since_accepted < TTB_CAN_MAX_COUNTER_DELTA * (uint32_t)frame->cycle_scans) {
            unsigned delta = (unsigned)(counter + TTB_CAN_COUNTER_MODULO - monitor->last_counter) % TTB_CAN_COUNTER_MODULO;
            if (delta == 0) {
                verdict = TTB_CAN_REPEATED;
            } else if (delta > TTB_CAN_MAX_COUNTER_DELTA) {
                verdict = TTB_CAN_OLD;
            }
        }
        if (verdict == TTB_CAN_ACCEPTED) {
            monitor->has_counter = 1;
            monitor->last_counter = counter;
            monitor->scans_since_accepted = 0;
            monitor->accepted_in_cycle = 1;
        }
    }
    monitor->verdicts[verdict]++;
    return verdict;
}

int ttb_can_end_cycle(const ttb_can_frame_t *frame, ttb_can_monitor_t *monitor) {
    if (monitor->accepted_in_cycle) {
        monitor->accepted_in_cycle = 0;
        monitor->scans_since_accepted = 0;
        return 0;
    }
    monitor->scans_since_accepted++;
    return monitor->scans_since_accepted >= frame->cycle_scans;
}

void ttb_can_sender_reset(ttb_can_sender_t *sender) { memset(sender, 0, sizeof *sender); }

void ttb_can_sender_restart(ttb_can_sender_t *sender) { sender->has_payload = 0; }

unsigned ttb_can_control_command(const uint8_t *data, int length) {
    if (length != TTB_CAN_CONTROL_BYTES || (data[1] != 0u && data[1] != TTB_CAN_PLC_NODE_ID)) {
        return 0;
    }
    return data[0];
}

int ttb_can_due(const ttb_can_frame_t *frame, ttb_can_sender_t *sender, const uint8_t *area) {
    uint8_t payload[TTB_CAN_MAX_FRAME_BYTES];
    sender->scans_since_sent++;
    if (frame->cycle_scans <= 1 || !sender->has_payload) {
        return 1;
    }
    ttb_can_payload(frame, area, payload);
    return sender->scans_since_sent >= frame->cycle_scans || memcmp(payload, sender->last_payload, frame->length) != 0;
}

void ttb_can_send_pack(const ttb_can_frame_t *frame, ttb_can_sender_t *sender, const uint8_t *area, uint8_t *data) {
    sender->counter = (uint8_t)((sender->counter + 1u) % TTB_CAN_COUNTER_MODULO);
    ttb_can_payload(frame, area, sender->last_payload);
    sender->has_payload = 1;
    sender->scans_since_sent = 0;
    ttb_can_pack(frame, area, sender->counter, data);
}

void ttb_can_write_comm_status(uint8_t *input_area, uint64_t stale_bits) {
#if TTB_COMM_STATUS_OFFSET >= 0
    write_le(input_area + TTB_COMM_STATUS_OFFSET, TTB_COMM_STATUS_BYTES, stale_bits);
#else
    (void)input_area;
    (void)stale_bits;
#endif
}
