/* The rig's end of the shared-memory image, loaded by sil/transport/segment.py.
 *
 * `ttb_shm_exchange` has the signature of the PLC library's ttb_step, so the
 * rig's compiled loop calls it by address exactly like the in-process scan:
 * it publishes the inputs, wakes the soft-PLC and waits for its answer.
 * `ttb_shm_send` and `ttb_shm_collect` (same signature) are its two halves:
 * the loop sends, advances the plant (which needs the previous scan's
 * outputs, not this one's) while the soft-PLC scans on the other core, then
 * collects. A
 * peer that does not answer within the bound timeout sets the error flag
 * and the call returns (the outputs keep their last values); every later
 * call returns at once until the rig has read the flag and cleared it. The
 * rig checks the flag after each block of scans and raises.
 *
 * One bound segment per loaded copy of this library (the exchange has no
 * context argument); the rig loads a private copy per transport.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "ttb_shm.h"

enum ttb_client_error { TTB_OK = 0, TTB_ERR_TIMEOUT = 1, TTB_ERR_PEER = 2, TTB_ERR_UNBOUND = 3 };

static ttb_shm_t *bound;
static int64_t bound_timeout_ns;
static int32_t error_code;
static int64_t error_request;

void *ttb_client_create(const char *name, int64_t layout_hash, uint32_t layout_version, uint32_t input_size,
                        uint32_t output_size, int64_t tick_ns, uint32_t mode, int32_t comm_status_offset,
                        uint32_t comm_status_bytes, uint32_t stale_after_scans, char *error, size_t error_bytes) {
    ttb_shm_t *shm = calloc(1, sizeof *shm);
    if (!shm) {
        return NULL;
    }
    shm->fd = -1;
    if (ttb_shm_create_segment(shm, name, layout_hash, layout_version, input_size, output_size, tick_ns, mode,
                               comm_status_offset, comm_status_bytes, stale_after_scans, error, error_bytes) != 0) {
        free(shm);
        return NULL;
    }
    return shm;
}

void *ttb_client_attach(const char *name, int64_t layout_hash, uint32_t input_size, uint32_t output_size,
                        char *error, size_t error_bytes) {
    ttb_shm_t *shm = calloc(1, sizeof *shm);
    if (!shm) {
        return NULL;
    }
    shm->fd = -1;
    if (ttb_shm_attach_segment(shm, name, layout_hash, input_size, output_size, error, error_bytes) != 0) {
        free(shm);
        return NULL;
    }
    return shm;
}

void ttb_client_free(void *handle) {
    ttb_shm_t *shm = handle;
    if (!shm) {
        return;
    }
    if (bound == shm) {
        bound = NULL;
    }
    ttb_shm_detach_segment(shm);
    free(shm);
}

int32_t ttb_client_unlink(const char *name) { return shm_unlink(name) == 0 ? 0 : errno; }

void ttb_client_bind(void *handle, int64_t timeout_ns) {
    bound = handle;
    bound_timeout_ns = timeout_ns;
    error_code = TTB_OK;
    error_request = 0;
}

int32_t ttb_client_error(void) { return error_code; }

int64_t ttb_client_error_request(void) { return error_request; }

void ttb_client_clear_error(void) {
    error_code = TTB_OK;
    error_request = 0;
}

static int peer_gone(const ttb_shm_header_t *header) {
    uint32_t state = ttb_load(&header->plc_state);
    return state == TTB_PLC_REFUSED || state == TTB_PLC_STOPPED || state == TTB_PLC_FAILED;
}

/* the first half of a request of the lockstep handshake: its sequence number */
static uint32_t post(ttb_shm_t *shm, uint32_t command) {
    ttb_shm_header_t *header = shm->header;
    uint32_t sequence = ttb_load(&header->in_seq) + 1u;
    ttb_store(&header->command, command);
    ttb_store(&header->in_seq, sequence);
    ttb_wake(header, &header->in_seq);
    return sequence;
}

/* the second half: wait for the answer to `sequence`; 0, or a ttb_client_error */
static int32_t await_answer(ttb_shm_t *shm, uint32_t sequence, int64_t deadline) {
    ttb_shm_header_t *header = shm->header;
    for (;;) {
        uint32_t answered = ttb_load(&header->out_seq);
        if (answered == sequence) {
            return TTB_OK;
        }
        if (peer_gone(header)) {
            return TTB_ERR_PEER;
        }
        if (ttb_wait_change(header, &header->out_seq, answered, deadline) != 0 && ttb_load(&header->out_seq) != sequence) {
            return peer_gone(header) ? TTB_ERR_PEER : TTB_ERR_TIMEOUT;
        }
    }
}

/* one request of the lockstep handshake: 0, or a ttb_client_error */
static int32_t request(ttb_shm_t *shm, uint32_t command, int64_t timeout_ns, int64_t *number) {
    int64_t deadline = ttb_now_ns() + timeout_ns;
    uint32_t sequence = post(shm, command);
    *number = sequence;
    return await_answer(shm, sequence, deadline);
}

static int has_pending; /* a scan was sent and not yet collected */
static uint32_t pending;  /* its request number */
static int64_t pending_deadline;

void ttb_shm_send(const uint8_t *in, uint8_t *out) {
    (void)out;
    if (error_code != TTB_OK) {
        return;
    }
    if (!bound) {
        error_code = TTB_ERR_UNBOUND;
        return;
    }
    pending_deadline = ttb_now_ns() + bound_timeout_ns;
    ttb_seqlock_write(&bound->header->in_lock, bound->input, in, bound->header->input_size);
    pending = post(bound, TTB_CMD_SCAN);
    has_pending = 1;
}

void ttb_shm_collect(const uint8_t *in, uint8_t *out) {
    uint32_t sequence = pending;
    int32_t result;
    (void)in;
    if (!has_pending || error_code != TTB_OK) {
        has_pending = 0;
        return; /* failed already, or nothing sent: the outputs keep their last values */
    }
    has_pending = 0;
    result = await_answer(bound, sequence, pending_deadline);
    if (result != TTB_OK) {
        error_code = result;
        error_request = sequence;
        return;
    }
    if (ttb_seqlock_read(&bound->header->out_lock, out, bound->output, bound->header->output_size) != 0) {
        error_code = TTB_ERR_PEER;
        error_request = sequence;
    }
}

void ttb_shm_exchange(const uint8_t *in, uint8_t *out) {
    ttb_shm_send(in, out);
    ttb_shm_collect(in, out);
}

int32_t ttb_client_request(void *handle, uint32_t command, int64_t timeout_ns) {
    int64_t number = 0;
    return request(handle, command, timeout_ns, &number);
}

int32_t ttb_client_wait_attached(void *handle, int64_t timeout_ns) {
    ttb_shm_t *shm = handle;
    int64_t deadline = ttb_now_ns() + timeout_ns;
    for (;;) {
        uint32_t state = ttb_load(&shm->header->plc_state);
        if (state != TTB_PLC_ABSENT) {
            return (int32_t)state;
        }
        if (ttb_wait_change(shm->header, &shm->header->plc_state, state, deadline) != 0) {
            return TTB_PLC_ABSENT;
        }
    }
}

void ttb_client_request_stop(void *handle) {
    ttb_shm_t *shm = handle;
    ttb_store(&shm->header->stop_request, 1u);
    ttb_wake(shm->header, &shm->header->in_seq);
}

int32_t ttb_client_info_count(void) { return TTB_INFO_COUNT; }

void ttb_client_info(void *handle, int64_t *info) { ttb_shm_fill_info(((ttb_shm_t *)handle)->header, info); }

void ttb_client_message(void *handle, char *text, size_t bytes) {
    ttb_shm_t *shm = handle;
    if (bytes) {
        memcpy(text, shm->header->message, bytes < TTB_SHM_MESSAGE_BYTES ? bytes : TTB_SHM_MESSAGE_BYTES);
        text[bytes - 1] = '\0';
    }
}

int32_t ttb_client_header_bytes(void) { return (int32_t)sizeof(ttb_shm_header_t); }

/* free-running mode: publish inputs whenever the rig has new ones, read the latest outputs */
void ttb_client_publish(void *handle, const uint8_t *in) {
    ttb_shm_t *shm = handle;
    ttb_seqlock_write(&shm->header->in_lock, shm->input, in, shm->header->input_size);
    __atomic_add_fetch(&shm->header->in_seq, 1u, __ATOMIC_SEQ_CST);
}

int32_t ttb_client_read_outputs(void *handle, uint8_t *out) {
    ttb_shm_t *shm = handle;
    return ttb_seqlock_read(&shm->header->out_lock, out, shm->output, shm->header->output_size);
}

/* tests: corrupt a header field to check that attach refuses it */
void ttb_client_poke_header(void *handle, int32_t field, int64_t value) {
    ttb_shm_header_t *header = ((ttb_shm_t *)handle)->header;
    switch (field) {
    case 0: header->magic = (uint64_t)value; break;
    case 1: header->version = (uint32_t)value; break;
    case 2: header->layout_hash = value; break;
    default: break;
    }
}
