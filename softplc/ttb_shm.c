/* Shared-memory segment life and synchronisation, for both ends. See ttb_shm.h. */
#define _GNU_SOURCE
#include "ttb_shm.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#if defined(__linux__)
#include <linux/futex.h>
#include <sys/syscall.h>
#endif

#define TTB_SPIN_NS 30000LL        /* spin this long before sleeping: a scan is microseconds */
#define TTB_YIELD_NS 3000LL        /* past this, yield the core while spinning: on a busy machine the
                                      peer may be waiting for this very core */
#define TTB_SLEEP_SLICE_NS 10000000LL /* longest single sleep while waiting */
#define TTB_SEQLOCK_PATIENCE_NS 1000000LL /* a copy of a few hundred bytes takes well under this */

static void cpu_relax(void) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

static size_t align_up(size_t value, size_t to) { return (value + to - 1) / to * to; }

size_t ttb_shm_segment_bytes(uint32_t input_size, uint32_t output_size) {
    return align_up(sizeof(ttb_shm_header_t), TTB_SHM_AREA_ALIGN) + align_up(input_size, TTB_SHM_AREA_ALIGN) +
           align_up(output_size, TTB_SHM_AREA_ALIGN);
}

static void say(char *error, size_t error_bytes, const char *text) {
    if (error && error_bytes) {
        snprintf(error, error_bytes, "%s", text);
    }
}

static void point_areas(ttb_shm_t *shm) {
    uint8_t *base = (uint8_t *)shm->header;
    shm->input = base + shm->header->input_offset;
    shm->output = base + shm->header->output_offset;
}

int ttb_shm_create_segment(ttb_shm_t *shm, const char *name, int64_t layout_hash, uint32_t layout_version,
                           uint32_t input_size, uint32_t output_size, int64_t tick_ns, uint32_t mode,
                           int32_t comm_status_offset, uint32_t comm_status_bytes, uint32_t stale_after_scans,
                           char *error, size_t error_bytes) {
    char text[TTB_SHM_MESSAGE_BYTES + 128];
    size_t bytes = ttb_shm_segment_bytes(input_size, output_size);
    ttb_shm_header_t *header;
    /* owner-only from the first instant: O_EXCL so an existing segment is never adopted */
    int fd = shm_open(name, O_CREAT | O_EXCL | O_RDWR, S_IRUSR | S_IWUSR);
    if (fd < 0) {
        snprintf(text, sizeof text, "cannot create shared-memory segment %s: %s", name, strerror(errno));
        say(error, error_bytes, text);
        return -1;
    }
    if (fchmod(fd, S_IRUSR | S_IWUSR) != 0 || ftruncate(fd, (off_t)bytes) != 0) {
        snprintf(text, sizeof text, "cannot size shared-memory segment %s: %s", name, strerror(errno));
        say(error, error_bytes, text);
        close(fd);
        shm_unlink(name);
        return -1;
    }
    header = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    if (header == MAP_FAILED) {
        snprintf(text, sizeof text, "cannot map shared-memory segment %s: %s", name, strerror(errno));
        say(error, error_bytes, text);
        close(fd);
        shm_unlink(name);
        return -1;
    }
    memset(header, 0, bytes);
    header->version = TTB_SHM_VERSION;
    header->header_bytes = (uint32_t)sizeof(ttb_shm_header_t);
    header->layout_version = layout_version;
    header->mode = mode;
    header->layout_hash = layout_hash;
    header->tick_ns = tick_ns;
    header->input_offset = (uint32_t)align_up(sizeof(ttb_shm_header_t), TTB_SHM_AREA_ALIGN);
    header->input_size = input_size;
    header->output_offset = header->input_offset + (uint32_t)align_up(input_size, TTB_SHM_AREA_ALIGN);
    header->output_size = output_size;
    header->owner_pid = (int32_t)getpid();
    header->comm_status_offset = comm_status_offset;
    header->comm_status_bytes = comm_status_bytes;
    header->stale_after_scans = stale_after_scans;
    header->plc_state = TTB_PLC_ABSENT;
    /* the magic last: whoever sees it sees a complete header */
    __atomic_store_n(&header->magic, TTB_SHM_MAGIC, __ATOMIC_RELEASE);
    shm->header = header;
    shm->bytes = bytes;
    shm->fd = fd;
    point_areas(shm);
    return 0;
}

int ttb_shm_open_segment(ttb_shm_t *shm, const char *name, char *error, size_t error_bytes) {
    char text[TTB_SHM_MESSAGE_BYTES + 128];
    struct stat info;
    ttb_shm_header_t *header;
    int fd = shm_open(name, O_RDWR, 0);
    shm->header = NULL;
    shm->fd = -1;
    if (fd < 0) {
        snprintf(text, sizeof text, "cannot open shared-memory segment %s: %s", name, strerror(errno));
        say(error, error_bytes, text);
        return -1;
    }
    if (fstat(fd, &info) != 0) {
        snprintf(text, sizeof text, "cannot stat shared-memory segment %s: %s", name, strerror(errno));
        goto refuse;
    }
    if (info.st_uid != geteuid()) {
        snprintf(text, sizeof text, "segment %s belongs to uid %ld, not to this user (uid %ld): refused", name,
                 (long)info.st_uid, (long)geteuid());
        goto refuse;
    }
    if (info.st_mode & (S_IRWXG | S_IRWXO)) {
        snprintf(text, sizeof text, "segment %s is open to other users (mode %03o); only owner-only segments "
                 "are attached", name, (unsigned)(info.st_mode & 0777));
        goto refuse;
    }
    if ((size_t)info.st_size < sizeof(ttb_shm_header_t)) {
        snprintf(text, sizeof text, "segment %s (%ld bytes) is too small to hold an image header: not a ttb "
                 "segment", name, (long)info.st_size);
        goto refuse;
    }
    header = mmap(NULL, (size_t)info.st_size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    if (header == MAP_FAILED) {
        snprintf(text, sizeof text, "cannot map shared-memory segment %s: %s", name, strerror(errno));
        goto refuse;
    }
    if (__atomic_load_n(&header->magic, __ATOMIC_ACQUIRE) != TTB_SHM_MAGIC) {
        snprintf(text, sizeof text, "segment %s has magic %#llx, not %#llx: not a ttb image segment", name,
                 (unsigned long long)header->magic, (unsigned long long)TTB_SHM_MAGIC);
        munmap(header, (size_t)info.st_size);
        goto refuse;
    }
    if (header->version != TTB_SHM_VERSION || header->header_bytes != sizeof(ttb_shm_header_t)) {
        snprintf(text, sizeof text, "segment %s has header version %u (%u bytes); this runtime speaks version %u "
                 "(%u bytes)", name, header->version, header->header_bytes, TTB_SHM_VERSION,
                 (unsigned)sizeof(ttb_shm_header_t));
        munmap(header, (size_t)info.st_size);
        goto refuse;
    }
    shm->header = header;
    shm->bytes = (size_t)info.st_size;
    shm->fd = fd;
    return 0;
refuse:
    say(error, error_bytes, text);
    close(fd);
    return -1;
}

int ttb_shm_check_layout(ttb_shm_t *shm, const char *name, int64_t layout_hash, uint32_t input_size,
                         uint32_t output_size, char *error, size_t error_bytes) {
    char text[TTB_SHM_MESSAGE_BYTES + 128];
    const ttb_shm_header_t *header = shm->header;
    if (header->layout_hash != layout_hash) {
        snprintf(text, sizeof text, "segment %s was laid out for another I/O layout (hash %#llx, expected "
                 "%#llx); rebuild the PLC or restart the rig", name, (unsigned long long)header->layout_hash,
                 (unsigned long long)layout_hash);
        say(error, error_bytes, text);
        return -1;
    }
    if (header->input_size != input_size || header->output_size != output_size ||
        ttb_shm_segment_bytes(input_size, output_size) > shm->bytes) {
        snprintf(text, sizeof text, "segment %s has areas of %u/%u bytes, expected %u/%u", name,
                 header->input_size, header->output_size, input_size, output_size);
        say(error, error_bytes, text);
        return -1;
    }
    point_areas(shm);
    return 0;
}

int ttb_shm_attach_segment(ttb_shm_t *shm, const char *name, int64_t layout_hash, uint32_t input_size,
                           uint32_t output_size, char *error, size_t error_bytes) {
    if (ttb_shm_open_segment(shm, name, error, error_bytes) != 0) {
        return -1;
    }
    if (ttb_shm_check_layout(shm, name, layout_hash, input_size, output_size, error, error_bytes) != 0) {
        ttb_shm_detach_segment(shm);
        return -1;
    }
    return 0;
}

void ttb_shm_detach_segment(ttb_shm_t *shm) {
    if (shm->header) {
        munmap(shm->header, shm->bytes);
        shm->header = NULL;
    }
    if (shm->fd >= 0) {
        close(shm->fd);
        shm->fd = -1;
    }
}

void ttb_shm_set_message(ttb_shm_header_t *header, const char *text) {
    snprintf(header->message, sizeof header->message, "%s", text);
}

void ttb_shm_fill_info(const ttb_shm_header_t *h, int64_t *info) {
    info[TTB_INFO_PLC_STATE] = (int64_t)ttb_load(&h->plc_state);
    info[TTB_INFO_PLC_PID] = h->plc_pid;
    info[TTB_INFO_OWNER_PID] = h->owner_pid;
    info[TTB_INFO_MODE] = h->mode;
    info[TTB_INFO_IN_SEQ] = (int64_t)ttb_load(&h->in_seq);
    info[TTB_INFO_OUT_SEQ] = (int64_t)ttb_load(&h->out_seq);
    info[TTB_INFO_CYCLE_COUNT] = (int64_t)__atomic_load_n(&h->cycle_count, __ATOMIC_ACQUIRE);
    info[TTB_INFO_VIRTUAL_TIME_NS] = __atomic_load_n(&h->virtual_time_ns, __ATOMIC_ACQUIRE);
    info[TTB_INFO_LAYOUT_HASH] = h->layout_hash;
    info[TTB_INFO_TICK_NS] = h->tick_ns;
    info[TTB_INFO_INPUT_SIZE] = h->input_size;
    info[TTB_INFO_OUTPUT_SIZE] = h->output_size;
    info[TTB_INFO_STAT_SCANS] = (int64_t)h->stat_scans;
    info[TTB_INFO_STAT_OVERRUNS] = (int64_t)h->stat_overruns;
    info[TTB_INFO_STAT_PERIOD_SUM_NS] = h->stat_period_sum_ns;
    info[TTB_INFO_STAT_JITTER_MAX_NS] = h->stat_jitter_max_ns;
    info[TTB_INFO_STAT_EXEC_SUM_NS] = h->stat_exec_sum_ns;
    info[TTB_INFO_STAT_EXEC_MAX_NS] = h->stat_exec_max_ns;
    info[TTB_INFO_STAT_STALE_SCANS] = (int64_t)h->stat_stale_scans;
}

uint32_t ttb_load(const uint32_t *word) { return __atomic_load_n(word, __ATOMIC_ACQUIRE); }

void ttb_store(uint32_t *word, uint32_t value) { __atomic_store_n(word, value, __ATOMIC_RELEASE); }

int64_t ttb_now_ns(void) {
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (int64_t)now.tv_sec * 1000000000LL + now.tv_nsec;
}

static void sleep_on(ttb_shm_header_t *header, uint32_t *word, uint32_t value, int64_t slice_ns) {
    struct timespec rel;
    rel.tv_sec = (time_t)(slice_ns / 1000000000LL);
    rel.tv_nsec = (long)(slice_ns % 1000000000LL);
#if defined(__linux__)
    /* counted before the kernel checks *word: a waker that changed it either sees the count
     * or the kernel sees the change (both are sequentially consistent) */
    __atomic_add_fetch(&header->sleepers, 1u, __ATOMIC_SEQ_CST);
    /* not FUTEX_PRIVATE: the word lives in memory shared between processes */
    syscall(SYS_futex, word, FUTEX_WAIT, value, &rel, NULL, 0);
    __atomic_sub_fetch(&header->sleepers, 1u, __ATOMIC_SEQ_CST);
#else
    (void)header;
    (void)word;
    (void)value;
    if (rel.tv_sec == 0 && rel.tv_nsec > 50000L) {
        rel.tv_nsec = 50000L; /* no futex: poll every 50 us */
    }
    nanosleep(&rel, NULL);
#endif
}

int ttb_wait_change(ttb_shm_header_t *header, uint32_t *word, uint32_t value, int64_t deadline_ns) {
    int64_t start = ttb_now_ns(), now = start;
    unsigned spins = 0;
    while (ttb_load(word) == value) {
        cpu_relax();
        if ((++spins & 63u) == 0) {
            now = ttb_now_ns();
            if (now >= deadline_ns) {
                return 1;
            }
            if (now - start > TTB_SPIN_NS) {
                int64_t slice = deadline_ns - now;
                sleep_on(header, word, value, slice < TTB_SLEEP_SLICE_NS ? slice : TTB_SLEEP_SLICE_NS);
            } else if (now - start > TTB_YIELD_NS) {
                sched_yield();
            }
        }
    }
    return 0;
}

void ttb_wake(ttb_shm_header_t *header, uint32_t *word) {
#if defined(__linux__)
    __atomic_thread_fence(__ATOMIC_SEQ_CST); /* the change to *word before the look at the count */
    if (__atomic_load_n(&header->sleepers, __ATOMIC_SEQ_CST) != 0) {
        syscall(SYS_futex, word, FUTEX_WAKE, INT_MAX, NULL, NULL, 0);
    }
#else
    (void)header;
    (void)word;
#endif
}

void ttb_seqlock_write(uint32_t *lock, uint8_t *dst, const uint8_t *src, size_t bytes) {
    __atomic_add_fetch(lock, 1u, __ATOMIC_SEQ_CST); /* odd: being written */
    memcpy(dst, src, bytes);
    __atomic_add_fetch(lock, 1u, __ATOMIC_SEQ_CST);
}

int ttb_seqlock_read(uint32_t *lock, uint8_t *dst, const uint8_t *src, size_t bytes) {
    int64_t deadline = 0;
    unsigned tries = 0;
    for (;;) {
        uint32_t before = __atomic_load_n(lock, __ATOMIC_ACQUIRE);
        if (!(before & 1u)) {
            memcpy(dst, src, bytes);
            __atomic_thread_fence(__ATOMIC_ACQUIRE);
            if (__atomic_load_n(lock, __ATOMIC_ACQUIRE) == before) {
                return 0;
            }
        }
        /* a writer that died mid-write leaves the lock odd for ever: give up after a while */
        if ((++tries & 255u) == 0) {
            int64_t now = ttb_now_ns();
            if (deadline == 0) {
                deadline = now + TTB_SEQLOCK_PATIENCE_NS;
            } else if (now > deadline) {
                return 1;
            }
        }
        cpu_relax();
    }
}
