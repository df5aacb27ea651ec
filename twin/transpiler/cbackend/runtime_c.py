"""The C run-time of generated programs: the error record and index checks, and the ports of
twin/transpiler/runtime.py's S7 helpers (division, pow over CPython's math.pow, rounding, shifts), so that
the C backend computes what the Python backend computes."""

INCLUDES = "#include <math.h>\n#include <setjmp.h>\n#include <stdint.h>\n#include <string.h>\n#include <time.h>\n"
# error codes recorded in g->err_code (twin.transpiler.cbackend.cprogram turns them into messages)
ERR_INDEX, ERR_INDEX_ABOVE, ERR_STEP, ERR_RECURSION, ERR_ZERO_DIVISION, ERR_CLOCK = 1, 2, 3, 4, 5, 6
PRELUDE = f"#define SCL_ERR_CLOCK {ERR_CLOCK}\n" + r'''
static const double scl_nan = NAN;
static const double scl_inf = INFINITY;

static void scl_fail(scl_G *g, int code, int file, int line, int64_t index, int64_t lo, int64_t hi) {
    g->err_code = code; g->err_file = file; g->err_line = line;
    g->err_index = index; g->err_lo = lo; g->err_hi = hi;
    longjmp(g->jmp, code);
}
/* 1-D index: below the lower bound names the index (Python backend: _oob), above it does not (IndexError) */
static inline int64_t scl_ix1(scl_G *g, int64_t i, int64_t lo, int64_t hi, int file, int line) {
    if (i < lo) scl_fail(g, 1, file, line, i, lo, hi);
    if (i > hi) scl_fail(g, 2, file, line, i, lo, hi);
    return i - lo;
}
static inline int64_t scl_ix1u(scl_G *g, uint64_t i, int64_t lo, int64_t hi, int file, int line) {
    if (i > (uint64_t)hi) scl_fail(g, 2, file, line, 0, lo, hi);
    return scl_ix1(g, (int64_t)i, lo, hi, file, line);
}
/* one index of a multi-dimensional array: both sides name the index */
static inline int64_t scl_ixn(scl_G *g, int64_t i, int64_t lo, int64_t hi, int file, int line) {
    if (i < lo || i > hi) scl_fail(g, 1, file, line, i, lo, hi);
    return i - lo;
}
static inline int64_t scl_ixnu(scl_G *g, uint64_t i, int64_t lo, int64_t hi, int file, int line) {
    if (i > (uint64_t)hi) scl_fail(g, 1, file, line, (int64_t)i, lo, hi);
    return scl_ixn(g, (int64_t)i, lo, hi, file, line);
}
/* the host's monotonic counter [s], as time.perf_counter: the default clock of RUNTIME */
static double scl_monotonic(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}
/* RUNTIME(MEM := mem): the seconds since the counter value in mem, which becomes the counter; the clock is
   g->clock (CProgram.set_runtime_clock); a failing Python clock sets g->clock_failed */
static double _sys_runtime(scl_G *g, double *mem, int file, int line) {
    double now = g->clock();
    if (g->clock_failed) { g->clock_failed = 0; scl_fail(g, SCL_ERR_CLOCK, file, line, 0, 0, 0); }
    double r = now - *mem;
    *mem = now;
    return r;
}
static inline double scl_fdiv0(double a, double b) {   /* runtime.fdiv0: a / +-0 */
    if (a != a || a == 0.0) return scl_nan;
    return copysign(scl_inf, a) * copysign(1.0, b);
}
static inline double scl_fdiv(double a, double b) { return b != 0.0 ? a / b : scl_fdiv0(a, b); }
static inline double scl_sqrt(double x) { return x >= 0.0 ? sqrt(x) : scl_nan; }
static inline double scl_ln(double x) { return x > 0.0 ? log(x) : (x == 0.0 ? -scl_inf : scl_nan); }
static inline double scl_log(double x) { return x > 0.0 ? log10(x) : (x == 0.0 ? -scl_inf : scl_nan); }
/* CPython's math functions: a NaN from a non-NaN argument is a domain error (the backend's NaN) */
static inline double scl_domain(double r, double x) { return (r != r && x == x) ? scl_nan : r; }
static inline double scl_sin(double x) { return scl_domain(sin(x), x); }
static inline double scl_cos(double x) { return scl_domain(cos(x), x); }
static inline double scl_tan(double x) { return scl_domain(tan(x), x); }
static inline double scl_asin(double x) { return scl_domain(asin(x), x); }
static inline double scl_acos(double x) { return scl_domain(acos(x), x); }
static inline double scl_exp(double x) { return exp(x); }
static inline double scl_atan(double x) { return atan(x); }
static inline int scl_odd(double y) { return y == floor(y) && fmod(fabs(y), 2.0) == 1.0; }
/* runtime.fpow over CPython's math.pow */
static double scl_pow(double x, double y) {
    if (!isfinite(x) || !isfinite(y)) {
        if (x != x) return y == 0.0 ? 1.0 : x;
        if (y != y) return x == 1.0 ? 1.0 : y;
        if (isinf(x)) {
            int odd_y = isfinite(y) && fmod(fabs(y), 2.0) == 1.0;
            if (y > 0.0) return odd_y ? x : fabs(x);
            if (y == 0.0) return 1.0;
            return odd_y ? copysign(0.0, x) : 0.0;
        }
        if (fabs(x) == 1.0) return 1.0;
        if (y > 0.0 && fabs(x) > 1.0) return y;
        if (y < 0.0 && fabs(x) < 1.0) return -y;
        return 0.0;
    }
    double r = pow(x, y);
    if (r != r) return x == 0.0 ? (scl_odd(y) ? copysign(scl_inf, x) : scl_inf) : scl_nan;
    if (isinf(r)) {
        if (x == 0.0) return scl_odd(y) ? copysign(scl_inf, x) : scl_inf;
        return (x < 0.0 && scl_odd(y)) ? -scl_inf : scl_inf;
    }
    return r;
}
/* an integral double modulo 2**64 */
static inline uint64_t scl_mod64(double r) {
    double m = fmod(r, 18446744073709551616.0);
    return m < 0.0 ? (uint64_t)0 - (uint64_t)(-m) : (uint64_t)m;
}
static inline double scl_round(double x, int mode) {
    switch (mode) {
    case 0: return nearbyint(x);
    case 1: return trunc(x);
    case 2: return ceil(x);
    default: return floor(x);
    }
}
/* runtime.to_int before the wrap: NaN and Inf give 0 */
static inline uint64_t scl_to_int(double x, int mode) {
    if (!isfinite(x)) return 0;
    return scl_mod64(scl_round(x, mode));
}
/* runtime.to_real_integral: an integral zero is +0.0 (a Python int converted back) */
static inline double scl_to_real_integral(double x, int mode) {
    if (!isfinite(x)) return x;
    double r = scl_round(x, mode);
    return r == 0.0 ? 0.0 : r;
}
static inline int64_t scl_idiv_s(int64_t a, int64_t b) {
    if (b == 0) return 0;
    if (b == -1) return (int64_t)((uint64_t)0 - (uint64_t)a);
    return a / b;
}
static inline int64_t scl_imod_s(int64_t a, int64_t b) {
    if (b == 0 || b == -1) return 0;
    return a % b;
}
static inline __int128 scl_idiv_w(__int128 a, __int128 b) { return b == 0 ? 0 : a / b; }
static inline __int128 scl_imod_w(__int128 a, __int128 b) { return b == 0 ? 0 : a % b; }
static inline uint64_t scl_shl(uint64_t u, __int128 n, int bits) { return (n < 0 || n >= bits) ? 0 : u << (int)n; }
static inline int64_t scl_shr_s(int64_t v, __int128 n, int bits) {
    if (n < 0 || n >= bits) return v >= 0 ? 0 : -1;
    return v >> (int)n;
}
static inline uint64_t scl_shr_u(uint64_t u, __int128 n, int bits) { return (n < 0 || n >= bits) ? 0 : u >> (int)n; }
static inline uint64_t scl_rol(uint64_t u, __int128 n, int bits) {
    int k = (int)(((n % bits) + bits) % bits);
    uint64_t mask = bits == 64 ? ~(uint64_t)0 : (((uint64_t)1 << bits) - 1);
    u &= mask;
    if (k == 0) return u;
    return ((u << k) | (u >> (bits - k))) & mask;
}
static inline uint64_t scl_ror(uint64_t u, __int128 n, int bits) {
    return scl_rol(u, bits - (int)(((n % bits) + bits) % bits), bits);
}
static inline uint64_t scl_setbits(uint64_t value, int shift, int width, uint64_t part, int bits) {
    uint64_t mask = (width == 64 ? ~(uint64_t)0 : (((uint64_t)1 << width) - 1)) << shift;
    return (value & ~mask) | ((part << shift) & mask);
}
'''
# Called from Python (declared in the cdef): what a host-side copy between C structs needs in one call.
_COPY_STRUCT = "typedef struct scl_copy { char *dst; const char *src; size_t size; int count; ptrdiff_t stride; } scl_copy;"
HOST_HELPERS = _COPY_STRUCT + r'''
/* `count` blocks of `size` bytes, the k-th at dst + k * stride from src + k * stride (e.g. the first DoFs of
   equally spaced arrays); one argument, the cheapest call from Python */
void scl_copy_strided(const scl_copy *c) {
    for (int k = 0; k < c->count; k++) memmove(c->dst + k * c->stride, c->src + k * c->stride, c->size);
}
'''
HOST_HELPERS_CDEF = _COPY_STRUCT + "\nvoid scl_copy_strided(const scl_copy *c);"
