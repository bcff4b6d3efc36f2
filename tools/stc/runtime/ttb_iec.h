/*
 * ttb_iec.h: runtime of the project's Structured Text compiler (tools/stc).
 *
 * The IEC 61131-3 elementary types with the C representation matiec uses
 * (so one host glue file serves both backends), and the standard functions
 * and function blocks, written from the IEC 61131-3 definitions. Where the
 * standard leaves a result open (rounding of REAL_TO_INT, TIME arithmetic,
 * out-of-range selectors) the functions compute what matiec's generated C
 * computes, operation for operation, so both backends agree bit for bit.
 *
 * Every symbol is static or prefixed stc_; the host defines __CURRENT_TIME
 * and the located-variable pointers.
 */
#ifndef TTB_IEC_H
#define TTB_IEC_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* ------------------------------------------------------------------ types */
typedef uint8_t BOOL;
typedef int8_t SINT;
typedef int16_t INT;
typedef int32_t DINT;
typedef int64_t LINT;
typedef uint8_t USINT;
typedef uint16_t UINT;
typedef uint32_t UDINT;
typedef uint64_t ULINT;
typedef uint8_t BYTE;
typedef uint16_t WORD;
typedef uint32_t DWORD;
typedef uint64_t LWORD;
typedef float REAL;
typedef double LREAL;

typedef struct {
    long int tv_sec;  /* seconds */
    long int tv_nsec; /* nanoseconds, same sign as tv_sec once normalised */
} IEC_TIMESPEC;
typedef IEC_TIMESPEC TIME;

#define STC_STRING_CAPACITY 126
typedef struct {
    uint8_t len;
    uint8_t body[STC_STRING_CAPACITY];
} STRING;

/* The host advances this clock once per scan; TON, TOF and TP read it. */
extern TIME __CURRENT_TIME;

/* Run-time errors (integer division by zero, array index out of bounds):
 * the operation yields 0, the count goes up and `where` keeps the ST
 * location of the first one ("file:line:col: what"). Defined by the
 * generated C. */
extern unsigned stc_runtime_error_count;
extern const char *stc_runtime_error_where;

static inline void stc_runtime_error(const char *where)
{
    if (stc_runtime_error_count == 0)
        stc_runtime_error_where = where;
    stc_runtime_error_count++;
}

/* ------------------------------------------------------------------ integer division */
/* ST '/' and MOD on integers, in the C type the operands are promoted to.
 * A zero divisor gives 0 and a run-time error; -1 is handled apart so the
 * most negative value cannot trap. */
#define STC_DEFINE_DIVISION(SUFFIX, CT, UCT)                                          \
    static inline CT stc_div_##SUFFIX(CT a, CT b, const char *where)                  \
    {                                                                                \
        if (b == 0) {                                                                \
            stc_runtime_error(where);                                                \
            return 0;                                                                \
        }                                                                            \
        if ((CT)-1 < 0 && b == (CT)-1)                                               \
            return (CT)((UCT)0 - (UCT)a);                                            \
        return a / b;                                                                \
    }                                                                                \
    static inline CT stc_mod_##SUFFIX(CT a, CT b, const char *where)                  \
    {                                                                                \
        if (b == 0) {                                                                \
            stc_runtime_error(where);                                                \
            return 0;                                                                \
        }                                                                            \
        if ((CT)-1 < 0 && b == (CT)-1)                                               \
            return 0;                                                                \
        return a % b;                                                                \
    }
STC_DEFINE_DIVISION(i32, int, unsigned int)
STC_DEFINE_DIVISION(u32, unsigned int, unsigned int)
STC_DEFINE_DIVISION(i64, int64_t, uint64_t)
STC_DEFINE_DIVISION(u64, uint64_t, uint64_t)

/* Array index: offset from the lower bound, checked against the length. */
static inline long stc_index(long index, long low, long length, const char *where)
{
    long offset = index - low;
    if ((unsigned long)offset >= (unsigned long)length) {
        stc_runtime_error(where);
        return 0;
    }
    return offset;
}

/* ------------------------------------------------------------------ TIME */
/* Bring tv_nsec back within one second of zero, on the side of tv_sec's
 * sign (a difference of exactly one second is left as it is, as matiec
 * does, because comparisons see it). */
static inline void stc_time_normalize(TIME *t)
{
    if (t->tv_nsec < -1000000000 || (t->tv_sec > 0 && t->tv_nsec < 0)) {
        t->tv_sec -= 1;
        t->tv_nsec += 1000000000;
    }
    if (t->tv_nsec > 1000000000 || (t->tv_sec < 0 && t->tv_nsec > 0)) {
        t->tv_sec += 1;
        t->tv_nsec -= 1000000000;
    }
}

/* A duration literal T#<d>d<h>h<m>m<s>s<ms>ms: total seconds in long double,
 * whole seconds truncated, the fraction scaled to nanoseconds. */
static inline TIME stc_time_lit(int sign, long double ms, long double s, long double m, long double h,
                                long double d)
{
    TIME t;
    long double total = (sign >= 0 ? 1 : -1) * ((((d * 24 + h) * 60 + m) * 60) + s + ms / 1e3);
    t.tv_sec = (long int)total;
    t.tv_nsec = (long int)((total - (long int)total) * 1e9);
    return t;
}

static inline long stc_time_cmp(TIME a, TIME b)
{
    return a.tv_sec == b.tv_sec ? a.tv_nsec - b.tv_nsec : a.tv_sec - b.tv_sec;
}

static inline TIME stc_time_add(TIME a, TIME b)
{
    TIME r;
    r.tv_sec = a.tv_sec + b.tv_sec;
    r.tv_nsec = a.tv_nsec + b.tv_nsec;
    stc_time_normalize(&r);
    return r;
}

static inline TIME stc_time_sub(TIME a, TIME b)
{
    TIME r;
    r.tv_sec = a.tv_sec - b.tv_sec;
    r.tv_nsec = a.tv_nsec - b.tv_nsec;
    stc_time_normalize(&r);
    return r;
}

/* TIME * number: seconds and nanoseconds scaled apart; the fraction of the
 * scaled seconds moves into the nanoseconds. */
static inline TIME stc_time_mul(TIME a, LREAL k)
{
    TIME r;
    LREAL seconds = a.tv_sec * k;
    long whole = (long)seconds;
    int nanos = (int)((LREAL)a.tv_nsec * k);
    int carry = nanos / 1000000000;
    int rest = nanos % 1000000000;
    r.tv_sec = whole + carry;
    r.tv_nsec = (long)((long)rest + (seconds - whole) * 1000000000);
    stc_time_normalize(&r);
    return r;
}

static inline TIME stc_time_div(TIME a, LREAL k, const char *where)
{
    TIME r;
    LREAL seconds;
    long whole;
    if (k == 0) {
        stc_runtime_error(where);
        r.tv_sec = 0;
        r.tv_nsec = 0;
        return r;
    }
    seconds = a.tv_sec / k;
    whole = (long)seconds;
    r.tv_sec = whole;
    r.tv_nsec = (long)(a.tv_nsec / k + (seconds - whole) * 1000000000);
    stc_time_normalize(&r);
    return r;
}

/* TIME conversions count in seconds (matiec's convention; TwinCAT counts ms). */
static inline TIME stc_int_to_time(LINT seconds)
{
    TIME t;
    t.tv_sec = seconds;
    t.tv_nsec = 0;
    return t;
}

static inline TIME stc_real_to_time(LREAL seconds)
{
    TIME t;
    t.tv_sec = seconds;
    t.tv_nsec = (seconds - (LINT)seconds) * 1000000000;
    return t;
}

static inline LREAL stc_time_to_real(TIME t)
{
    return (LREAL)t.tv_sec + ((LREAL)t.tv_nsec / 1000000000);
}

/* ------------------------------------------------------------------ REAL -> integer */
/* Round x + 0.5 (or x - 0.5) toward zero, except that an exact tie lands on
 * the even neighbour. "shifted is a whole number" is tested by converting it
 * there and back (fmod(shifted, 1) == 0 gives the same answer for every
 * double, NaN and infinities included, at ten times the cost). */
static inline LINT stc_round_shifted(LREAL shifted)
{
    LINT whole = (LINT)shifted;
    if ((LREAL)whole == shifted)
        return (whole / 2) * 2;
    return whole;
}

static inline LINT stc_real_to_sint(LREAL x)
{
    return x >= 0 ? stc_round_shifted(x + 0.5) : stc_round_shifted(x - 0.5);
}

static inline LINT stc_real_to_uint(LREAL x)
{
    return x >= 0 ? stc_round_shifted(x + 0.5) : 0;
}

/* ------------------------------------------------------------------ numeric functions */
static inline LREAL stc_expt(LREAL base, LREAL exponent)
{
    return pow(base, exponent);
}

#define STC_DEFINE_REAL_FUNCTIONS(T)                                                  \
    static inline T stc_SQRT_##T(T x) { return sqrt(x); }                            \
    static inline T stc_LN_##T(T x) { return log(x); }                               \
    static inline T stc_LOG_##T(T x) { return log10(x); }                            \
    static inline T stc_EXP_##T(T x) { return exp(x); }                              \
    static inline T stc_SIN_##T(T x) { return sin(x); }                              \
    static inline T stc_COS_##T(T x) { return cos(x); }                              \
    static inline T stc_TAN_##T(T x) { return tan(x); }                              \
    static inline T stc_ASIN_##T(T x) { return asin(x); }                            \
    static inline T stc_ACOS_##T(T x) { return acos(x); }                            \
    static inline T stc_ATAN_##T(T x) { return atan(x); }                            \
    static inline T stc_EXPT_##T(T x, LREAL y) { return stc_expt(x, y); }
STC_DEFINE_REAL_FUNCTIONS(REAL)
STC_DEFINE_REAL_FUNCTIONS(LREAL)

/* ABS keeps -0.0 as it is (a comparison, not fabs). */
#define STC_DEFINE_ABS_SIGNED(T) \
    static inline T stc_ABS_##T(T x) { return x < 0 ? -x : x; }
#define STC_DEFINE_ABS_UNSIGNED(T) \
    static inline T stc_ABS_##T(T x) { return x; }
STC_DEFINE_ABS_SIGNED(SINT)
STC_DEFINE_ABS_SIGNED(INT)
STC_DEFINE_ABS_SIGNED(DINT)
STC_DEFINE_ABS_SIGNED(LINT)
STC_DEFINE_ABS_SIGNED(REAL)
STC_DEFINE_ABS_SIGNED(LREAL)
STC_DEFINE_ABS_UNSIGNED(USINT)
STC_DEFINE_ABS_UNSIGNED(UINT)
STC_DEFINE_ABS_UNSIGNED(UDINT)
STC_DEFINE_ABS_UNSIGNED(ULINT)

/* ------------------------------------------------------------------ selection */
/* MAX and MIN keep the first operand unless the next is strictly larger
 * (smaller); LIMIT tests IN > MN first, then IN < MX. */
#define STC_DEFINE_SELECTION(T)                                                       \
    static inline T stc_MAX_##T(T a, T b) { return a < b ? b : a; }                  \
    static inline T stc_MIN_##T(T a, T b) { return a > b ? b : a; }                  \
    static inline T stc_LIMIT_##T(T mn, T in, T mx) { return in > mn ? (in < mx ? in : mx) : mn; } \
    static inline T stc_SEL_##T(BOOL g, T in0, T in1) { return g ? in1 : in0; }     \
    static inline T stc_ADD_##T(T a, T b) { return a + b; }                          \
    static inline T stc_SUB_##T(T a, T b) { return a - b; }                          \
    static inline T stc_MUL_##T(T a, T b) { return a * b; }                          \
    static inline T stc_MOVE_##T(T a) { return a; }
STC_DEFINE_SELECTION(BOOL)
STC_DEFINE_SELECTION(SINT)
STC_DEFINE_SELECTION(INT)
STC_DEFINE_SELECTION(DINT)
STC_DEFINE_SELECTION(LINT)
STC_DEFINE_SELECTION(USINT)
STC_DEFINE_SELECTION(UINT)
STC_DEFINE_SELECTION(UDINT)
STC_DEFINE_SELECTION(ULINT)
STC_DEFINE_SELECTION(BYTE)
STC_DEFINE_SELECTION(WORD)
STC_DEFINE_SELECTION(DWORD)
STC_DEFINE_SELECTION(LWORD)
STC_DEFINE_SELECTION(REAL)
STC_DEFINE_SELECTION(LREAL)

/* DIV as a function yields 0 for a zero divisor, REAL included. */
#define STC_DEFINE_DIV_FUNCTION(T) \
    static inline T stc_DIV_##T(T a, T b) { return b == 0 ? 0 : a / b; }
STC_DEFINE_DIV_FUNCTION(SINT)
STC_DEFINE_DIV_FUNCTION(INT)
STC_DEFINE_DIV_FUNCTION(DINT)
STC_DEFINE_DIV_FUNCTION(LINT)
STC_DEFINE_DIV_FUNCTION(USINT)
STC_DEFINE_DIV_FUNCTION(UINT)
STC_DEFINE_DIV_FUNCTION(UDINT)
STC_DEFINE_DIV_FUNCTION(ULINT)
STC_DEFINE_DIV_FUNCTION(REAL)
STC_DEFINE_DIV_FUNCTION(LREAL)

static inline TIME stc_MAX_TIME(TIME a, TIME b) { return stc_time_cmp(a, b) < 0 ? b : a; }
static inline TIME stc_MIN_TIME(TIME a, TIME b) { return stc_time_cmp(a, b) > 0 ? b : a; }
static inline TIME stc_LIMIT_TIME(TIME mn, TIME in, TIME mx)
{
    return stc_time_cmp(in, mn) > 0 ? (stc_time_cmp(in, mx) < 0 ? in : mx) : mn;
}
static inline TIME stc_SEL_TIME(BOOL g, TIME in0, TIME in1) { return g ? in1 : in0; }
static inline TIME stc_MOVE_TIME(TIME a) { return a; }

/* ------------------------------------------------------------------ STRING */
static inline STRING stc_string(const char *text, unsigned length)
{
    STRING s;
    memset(&s, 0, sizeof s);
    if (length > STC_STRING_CAPACITY)
        length = STC_STRING_CAPACITY;
    memcpy(s.body, text, length);
    s.len = (uint8_t)length;
    return s;
}

static inline int stc_string_cmp(STRING a, STRING b)
{
    int shorter = a.len < b.len ? a.len : b.len;
    int order = memcmp(a.body, b.body, (size_t)shorter);
    if (order != 0)
        return order;
    return a.len > b.len ? 1 : (a.len < b.len ? -1 : 0);
}

static inline STRING stc_string_concat(STRING a, STRING b)
{
    STRING r = a;
    unsigned room = STC_STRING_CAPACITY - r.len;
    unsigned take = b.len < room ? b.len : room;
    memcpy(r.body + r.len, b.body, take);
    r.len = (uint8_t)(r.len + take);
    return r;
}

static inline STRING stc_string_left(STRING s, long n)
{
    STRING r;
    memset(&r, 0, sizeof r);
    if (n < 0)
        return r;
    if (n > s.len)
        n = s.len;
    memcpy(r.body, s.body, (size_t)n);
    r.len = (uint8_t)n;
    return r;
}

static inline STRING stc_string_right(STRING s, long n)
{
    STRING r;
    memset(&r, 0, sizeof r);
    if (n < 0)
        return r;
    if (n > s.len)
        n = s.len;
    memcpy(r.body, s.body + (s.len - n), (size_t)n);
    r.len = (uint8_t)n;
    return r;
}

/* MID(IN, L, P): L characters from position P (1-based). */
static inline STRING stc_string_mid(STRING s, long n, long p)
{
    STRING r;
    memset(&r, 0, sizeof r);
    if (n < 0 || p < 0 || p > s.len)
        return r;
    p -= 1;
    if (p < 0)
        return r;
    if (n + p > s.len)
        n = s.len - p;
    memcpy(r.body, s.body + p, (size_t)n);
    r.len = (uint8_t)n;
    return r;
}

/* FIND: 1-based position of the first occurrence, 0 when absent. After a
 * partial match the scan resumes past the characters that matched, as
 * matiec's library does. */
static inline long stc_string_find(STRING s, STRING pattern)
{
    unsigned start = 0, matched = 0;
    if (!(pattern.len > 0 && s.len >= pattern.len))
        return 0;
    while (start + matched < s.len && matched < pattern.len) {
        if (s.body[start + matched] != pattern.body[matched]) {
            start += matched + 1;
            matched = 0;
        } else {
            matched++;
        }
    }
    return matched == pattern.len ? (long)start + 1 : 0;
}

/* INSERT(IN1, IN2, P): IN2 inserted after the first P characters of IN1. */
static inline STRING stc_string_insert(STRING a, STRING b, long p)
{
    STRING r;
    unsigned head, take, rest;
    memset(&r, 0, sizeof r);
    if (p < 0)
        return r;
    head = (uint8_t)p > a.len ? a.len : (uint8_t)p;
    memcpy(r.body, a.body, head);
    r.len = (uint8_t)head;
    take = b.len + r.len > STC_STRING_CAPACITY ? STC_STRING_CAPACITY - r.len : b.len;
    memcpy(r.body + r.len, b.body, take);
    r.len = (uint8_t)(r.len + take);
    rest = a.len - head < STC_STRING_CAPACITY - r.len ? a.len - head : STC_STRING_CAPACITY - r.len;
    memcpy(r.body + r.len, a.body + head, rest);
    r.len = (uint8_t)(r.len + rest);
    return r;
}

/* DELETE(IN, L, P): L characters removed from position P (1-based). L and P
 * are taken as 8-bit string positions, as matiec does. */
static inline STRING stc_string_delete(STRING s, long l, long p)
{
    STRING r;
    unsigned length, position, head;
    memset(&r, 0, sizeof r);
    if (l < 0 || p < 0)
        return r;
    length = (uint8_t)l;
    position = (uint8_t)p;
    head = position > s.len ? s.len : (position == 0 ? 0 : position - 1);
    memcpy(r.body, s.body, head);
    r.len = (uint8_t)head;
    if (s.len > head + length) {
        memcpy(r.body + r.len, s.body + head + length, s.len - head - length);
        r.len = (uint8_t)(r.len + s.len - head - length);
    }
    return r;
}

/* REPLACE(IN1, IN2, L, P): L characters of IN1 from position P replaced by IN2. */
static inline STRING stc_string_replace(STRING a, STRING b, long l, long p)
{
    STRING r;
    unsigned length, position, head, take;
    memset(&r, 0, sizeof r);
    if (l < 0 || p < 0)
        return r;
    length = (uint8_t)l;
    position = (uint8_t)p;
    head = position > a.len ? a.len : (position == 0 ? 0 : position - 1);
    memcpy(r.body, a.body, head);
    r.len = (uint8_t)head;
    take = b.len < length ? b.len : length;
    if (take + r.len > STC_STRING_CAPACITY)
        take = STC_STRING_CAPACITY - r.len;
    memcpy(r.body + r.len, b.body, take);
    r.len = (uint8_t)(r.len + take);
    position = head + length;
    if (r.len < STC_STRING_CAPACITY && position < a.len) {
        take = a.len - position;
        if (take > STC_STRING_CAPACITY - r.len)
            take = STC_STRING_CAPACITY - r.len;
        memcpy(r.body + r.len, a.body + position, take);
        r.len = (uint8_t)(r.len + take);
    }
    return r;
}

/* ------------------------------------------------------------------ standard function blocks */
typedef struct {
    BOOL CLK;
    BOOL Q;
    BOOL M; /* CLK of the previous call */
} stc_R_TRIG;
static inline void stc_R_TRIG_init(stc_R_TRIG *fb) { fb->CLK = 0; fb->Q = 0; fb->M = 0; }
static inline void stc_R_TRIG_body(stc_R_TRIG *fb)
{
    fb->Q = fb->CLK && !fb->M;
    fb->M = fb->CLK;
}

typedef struct {
    BOOL CLK;
    BOOL Q;
    BOOL M; /* NOT CLK of the previous call */
} stc_F_TRIG;
static inline void stc_F_TRIG_init(stc_F_TRIG *fb) { fb->CLK = 0; fb->Q = 0; fb->M = 0; }
static inline void stc_F_TRIG_body(stc_F_TRIG *fb)
{
    fb->Q = !fb->CLK && !fb->M;
    fb->M = !fb->CLK;
}

/* SR: set dominant; RS: reset dominant. */
typedef struct { BOOL S1, R, Q1; } stc_SR;
static inline void stc_SR_init(stc_SR *fb) { fb->S1 = 0; fb->R = 0; fb->Q1 = 0; }
static inline void stc_SR_body(stc_SR *fb) { fb->Q1 = fb->S1 || (!fb->R && fb->Q1); }

typedef struct { BOOL S, R1, Q1; } stc_RS;
static inline void stc_RS_init(stc_RS *fb) { fb->S = 0; fb->R1 = 0; fb->Q1 = 0; }
static inline void stc_RS_body(stc_RS *fb) { fb->Q1 = !fb->R1 && (fb->S || fb->Q1); }

/* Timers: a state machine over __CURRENT_TIME.
 * STATE 0 idle, 1 timing, 2 elapsed; an edge of IN is seen against PREV_IN. */
typedef struct {
    BOOL IN;
    TIME PT;
    BOOL Q;
    TIME ET;
    SINT STATE;
    BOOL PREV_IN;
    TIME CURRENT_TIME;
    TIME START_TIME;
} stc_TIMER;
typedef stc_TIMER stc_TON;
typedef stc_TIMER stc_TOF;
typedef stc_TIMER stc_TP;

static inline void stc_TIMER_init(stc_TIMER *fb)
{
    memset(fb, 0, sizeof *fb);
}
#define stc_TON_init stc_TIMER_init
#define stc_TOF_init stc_TIMER_init
#define stc_TP_init stc_TIMER_init

static inline int stc_timer_elapsed(const stc_TIMER *fb)
{
    return stc_time_cmp(stc_time_add(fb->START_TIME, fb->PT), fb->CURRENT_TIME) <= 0;
}

/* TON: Q rises PT after IN rose, falls with IN. */
static inline void stc_TON_body(stc_TIMER *fb)
{
    fb->CURRENT_TIME = __CURRENT_TIME;
    if (fb->STATE == 0 && !fb->PREV_IN && fb->IN) {
        fb->STATE = 1;
        fb->Q = 0;
        fb->START_TIME = fb->CURRENT_TIME;
    } else if (!fb->IN) {
        fb->ET.tv_sec = 0;
        fb->ET.tv_nsec = 0;
        fb->Q = 0;
        fb->STATE = 0;
    } else if (fb->STATE == 1) {
        if (stc_timer_elapsed(fb)) {
            fb->STATE = 2;
            fb->Q = 1;
            fb->ET = fb->PT;
        } else {
            fb->ET = stc_time_sub(fb->CURRENT_TIME, fb->START_TIME);
        }
    }
    fb->PREV_IN = fb->IN;
}

/* TOF: Q follows IN up at once and falls PT after IN fell. */
static inline void stc_TOF_body(stc_TIMER *fb)
{
    fb->CURRENT_TIME = __CURRENT_TIME;
    if (fb->STATE == 0 && fb->PREV_IN && !fb->IN) {
        fb->STATE = 1;
        fb->START_TIME = fb->CURRENT_TIME;
    } else if (fb->IN) {
        fb->ET.tv_sec = 0;
        fb->ET.tv_nsec = 0;
        fb->STATE = 0;
    } else if (fb->STATE == 1) {
        if (stc_timer_elapsed(fb)) {
            fb->STATE = 2;
            fb->ET = fb->PT;
        } else {
            fb->ET = stc_time_sub(fb->CURRENT_TIME, fb->START_TIME);
        }
    }
    fb->Q = fb->IN || (fb->STATE == 1);
    fb->PREV_IN = fb->IN;
}

/* TP: a rising IN starts a pulse of length PT that IN cannot cut short. */
static inline void stc_TP_body(stc_TIMER *fb)
{
    fb->CURRENT_TIME = __CURRENT_TIME;
    if (fb->STATE == 0 && !fb->PREV_IN && fb->IN) {
        fb->STATE = 1;
        fb->Q = 1;
        fb->START_TIME = fb->CURRENT_TIME;
    } else if (fb->STATE == 1) {
        if (stc_timer_elapsed(fb)) {
            fb->STATE = 2;
            fb->Q = 0;
            fb->ET = fb->PT;
        } else {
            fb->ET = stc_time_sub(fb->CURRENT_TIME, fb->START_TIME);
        }
    }
    if (fb->STATE == 2 && !fb->IN) {
        fb->ET.tv_sec = 0;
        fb->ET.tv_nsec = 0;
        fb->STATE = 0;
    }
    fb->PREV_IN = fb->IN;
}

/* Counters, one family per counter type (CTU, CTU_DINT, ...). */
#define STC_DEFINE_COUNTERS(SUFFIX, T)                                                \
    typedef struct { BOOL CU, R; T PV; BOOL Q; T CV; stc_R_TRIG CU_T; } stc_CTU##SUFFIX; \
    static inline void stc_CTU##SUFFIX##_init(stc_CTU##SUFFIX *fb)                     \
    { memset(fb, 0, sizeof *fb); }                                                   \
    static inline void stc_CTU##SUFFIX##_body(stc_CTU##SUFFIX *fb)                     \
    {                                                                                \
        fb->CU_T.CLK = fb->CU;                                                       \
        stc_R_TRIG_body(&fb->CU_T);                                                  \
        if (fb->R)                                                                   \
            fb->CV = 0;                                                              \
        else if (fb->CU_T.Q && fb->CV < fb->PV)                                      \
            fb->CV = fb->CV + 1;                                                     \
        fb->Q = fb->CV >= fb->PV;                                                    \
    }                                                                                \
    typedef struct { BOOL CD, LD; T PV; BOOL Q; T CV; stc_R_TRIG CD_T; } stc_CTD##SUFFIX; \
    static inline void stc_CTD##SUFFIX##_init(stc_CTD##SUFFIX *fb)                     \
    { memset(fb, 0, sizeof *fb); }                                                   \
    static inline void stc_CTD##SUFFIX##_body(stc_CTD##SUFFIX *fb)                     \
    {                                                                                \
        fb->CD_T.CLK = fb->CD;                                                       \
        stc_R_TRIG_body(&fb->CD_T);                                                  \
        if (fb->LD)                                                                  \
            fb->CV = fb->PV;                                                         \
        else if (fb->CD_T.Q && fb->CV > 0)                                           \
            fb->CV = fb->CV - 1;                                                     \
        fb->Q = fb->CV <= 0;                                                         \
    }                                                                                \
    typedef struct {                                                                 \
        BOOL CU, CD, R, LD; T PV; BOOL QU, QD; T CV; stc_R_TRIG CD_T, CU_T;          \
    } stc_CTUD##SUFFIX;                                                              \
    static inline void stc_CTUD##SUFFIX##_init(stc_CTUD##SUFFIX *fb)                   \
    { memset(fb, 0, sizeof *fb); }                                                   \
    static inline void stc_CTUD##SUFFIX##_body(stc_CTUD##SUFFIX *fb)                   \
    {                                                                                \
        fb->CD_T.CLK = fb->CD;                                                       \
        stc_R_TRIG_body(&fb->CD_T);                                                  \
        fb->CU_T.CLK = fb->CU;                                                       \
        stc_R_TRIG_body(&fb->CU_T);                                                  \
        if (fb->R)                                                                   \
            fb->CV = 0;                                                              \
        else if (fb->LD)                                                             \
            fb->CV = fb->PV;                                                         \
        else if (!(fb->CU_T.Q && fb->CD_T.Q)) {                                      \
            if (fb->CU_T.Q && fb->CV < fb->PV)                                       \
                fb->CV = fb->CV + 1;                                                 \
            else if (fb->CD_T.Q && fb->CV > 0)                                       \
                fb->CV = fb->CV - 1;                                                 \
        }                                                                            \
        fb->QU = fb->CV >= fb->PV;                                                   \
        fb->QD = fb->CV <= 0;                                                        \
    }
STC_DEFINE_COUNTERS(, INT)
STC_DEFINE_COUNTERS(_DINT, DINT)
STC_DEFINE_COUNTERS(_LINT, LINT)
STC_DEFINE_COUNTERS(_UDINT, UDINT)
STC_DEFINE_COUNTERS(_ULINT, ULINT)

#endif /* TTB_IEC_H */
