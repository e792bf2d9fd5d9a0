/* hoplite — shortest round-trip decimal text of a double, and the buffered output the
 * streaming writers share (results_priv.h).
 *
 * Digits: the shortest decimal that reads back (round to nearest, ties to even, as strtod
 * does) to exactly the double, and of those the one closest to it, computed with integer
 * arithmetic after Ulf Adams, "Ryu: fast float-to-string conversion" (PLDI 2018): the
 * interval of decimals that round to x is scaled by a 125-bit power of five (tables from
 * gen_pow5.py, exact) and its bounds are divided by 10 while they keep a digit apart. A
 * few tens of nanoseconds a number, where printf("%.17g") and a strtod check cost about a
 * microsecond. Debian has no C library for this (libdouble-conversion is C++ only), so it
 * is our own, checked against glibc's correctly rounded printf on random bit patterns and
 * edge values (tests/cli/test_results.c).
 *
 * Layout: as printf's "%.Pg" with P = max(15, number of digits): plain notation when the
 * decimal exponent X of the first digit is -4 <= X < P, else d.ddde±XX; no trailing zeros.
 * For every normal double this is exactly the text of the former "first of %.15g, %.16g,
 * %.17g that reads back" rule (a 15-digit decimal that rounds to x is the closest one, so
 * the digits agree); subnormals, which have fewer significant bits, now get their
 * shortest form too (5e-324, not 4.94065645841247e-324).
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "results_priv.h"

#include "pow5.h"

/* ceil(log2(5^e)) for 1 <= e <= 3528, and 1 for e = 0 */
static inline uint32_t pow5bits(int32_t e)
{
    return (uint32_t)(((uint32_t)e * 1217359u) >> 19) + 1;
}
/* floor(log10(2^e)) and floor(log10(5^e)), exact for 0 <= e <= 1650 and 2620 */
static inline uint32_t log10_pow2(int32_t e) { return ((uint32_t)e * 78913u) >> 18; }
static inline uint32_t log10_pow5(int32_t e) { return ((uint32_t)e * 732923u) >> 20; }

static inline int pow5_factor(uint64_t v)
{
    int n = 0;
    while (v % 5 == 0) {
        v /= 5;
        n++;
    }
    return n;
}

static inline int multiple_of_pow5(uint64_t v, uint32_t p) { return pow5_factor(v) >= (int)p; }
static inline int multiple_of_pow2(uint64_t v, uint32_t p)
{
    return (v & ((1ull << p) - 1)) == 0;
}

#ifndef __SIZEOF_INT128__
#error "results_num.c needs a 128-bit integer type (GCC and Clang on 64-bit targets)"
#endif
__extension__ typedef unsigned __int128 u128;

/* (m * mul) >> j, mul a 125-bit number in two halves, j >= 64 */
static inline uint64_t mul_shift(uint64_t m, const uint64_t *mul, int32_t j)
{
    u128 b0 = (u128)m * mul[0];
    u128 b2 = (u128)m * mul[1];
    return (uint64_t)(((b0 >> 64) + b2) >> (j - 64));
}

/* The shortest digits of a finite nonzero |x| given as IEEE fields: *out * 10^*e10. */
static void shortest(uint64_t mant, uint32_t bexp, uint64_t *out, int32_t *e10)
{
    int32_t e2;
    uint64_t m2;
    if (bexp == 0) {
        e2 = 1 - 1023 - 52 - 2;
        m2 = mant;
    } else {
        e2 = (int32_t)bexp - 1023 - 52 - 2;
        m2 = (1ull << 52) | mant;
    }
    const int even = (m2 & 1) == 0, accept = even;
    /* the interval of reals that round to x: (4*m2 - 1 - mm_shift, 4*m2 + 2) / 4 * 2^(e2+2);
     * its lower half is narrower at a power of two (the binade below is finer) */
    const uint64_t mv = 4 * m2;
    const uint32_t mm_shift = mant != 0 || bexp <= 1;
    uint64_t vr, vp, vm;
    int32_t e;
    int vm_tz = 0, vr_tz = 0;
    if (e2 >= 0) {
        const uint32_t q = log10_pow2(e2) - (e2 > 3);
        e = (int32_t)q;
        const int32_t k = HL_POW5_BITS + (int32_t)pow5bits((int32_t)q) - 1;
        const int32_t i = -e2 + (int32_t)q + k;
        vr = mul_shift(4 * m2, hl_pow5_inv[q], i);
        vp = mul_shift(4 * m2 + 2, hl_pow5_inv[q], i);
        vm = mul_shift(4 * m2 - 1 - mm_shift, hl_pow5_inv[q], i);
        if (q <= 21) {
            /* only here can the scaled bounds be exact multiples of 10^q */
            if (mv % 5 == 0)
                vr_tz = multiple_of_pow5(mv, q);
            else if (accept)
                vm_tz = multiple_of_pow5(mv - 1 - mm_shift, q);
            else
                vp -= (uint64_t)multiple_of_pow5(mv + 2, q);
        }
    } else {
        const uint32_t q = log10_pow5(-e2) - (-e2 > 1);
        e = (int32_t)q + e2;
        const int32_t i = -e2 - (int32_t)q;
        const int32_t k = (int32_t)pow5bits(i) - HL_POW5_BITS;
        const int32_t j = (int32_t)q - k;
        vr = mul_shift(4 * m2, hl_pow5[i], j);
        vp = mul_shift(4 * m2 + 2, hl_pow5[i], j);
        vm = mul_shift(4 * m2 - 1 - mm_shift, hl_pow5[i], j);
        if (q <= 1) {
            vr_tz = 1;
            if (accept)
                vm_tz = mm_shift == 1;
            else
                --vp;
        } else if (q < 63) {
            vr_tz = multiple_of_pow2(mv, q);
        }
    }
    int32_t removed = 0;
    uint8_t last = 0;
    uint64_t output;
    if (vm_tz || vr_tz) {
        /* the rare exact case: track trailing zeros to round ties to even */
        while (vp / 10 > vm / 10) {
            vm_tz &= vm % 10 == 0;
            vr_tz &= last == 0;
            last = (uint8_t)(vr % 10);
            vr /= 10;
            vp /= 10;
            vm /= 10;
            removed++;
        }
        if (vm_tz) {
            while (vm % 10 == 0) {
                vr_tz &= last == 0;
                last = (uint8_t)(vr % 10);
                vr /= 10;
                vp /= 10;
                vm /= 10;
                removed++;
            }
        }
        if (vr_tz && last == 5 && vr % 2 == 0)
            last = 4; /* exactly halfway: round to even */
        output = vr + ((vr == vm && (!accept || !vm_tz)) || last >= 5);
    } else {
        int round_up = 0;
        /* two digits at once first: most numbers lose more than one */
        if (vp / 100 > vm / 100) {
            round_up = vr % 100 >= 50;
            vr /= 100;
            vp /= 100;
            vm /= 100;
            removed += 2;
        }
        while (vp / 10 > vm / 10) {
            round_up = vr % 10 >= 5;
            vr /= 10;
            vp /= 10;
            vm /= 10;
            removed++;
        }
        output = vr + (vr == vm || round_up);
    }
    *out = output;
    *e10 = e + removed;
}

size_t hl_num_format(double x, char *buf)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    char *p = buf;
    if (bits >> 63)
        *p++ = '-';
    const uint64_t mant = bits & ((1ull << 52) - 1);
    const uint32_t bexp = (uint32_t)((bits >> 52) & 0x7ff);
    if (bexp == 0 && mant == 0) {
        *p++ = '0';
        *p = '\0';
        return (size_t)(p - buf);
    }
    uint64_t digits;
    int32_t e10;
    /* A whole number below 2^53 is its own shortest form (the digits, trailing zeros
     * dropped below): another decimal of fewer digits differs from it by 1 or more, over
     * half its spacing, so it reads back to another double (Ryu's d2d_small_int). Logged
     * sources, set points and counts are often such numbers, and take Ryu's slow,
     * digit-by-digit exact path. */
    const int32_t sh = 1075 - (int32_t)bexp; /* x = (2^52 + mant) / 2^sh */
    const uint64_t m2 = (1ull << 52) | mant;
    if (bexp != 0 && sh >= 0 && sh <= 52 && (m2 & ((1ull << sh) - 1)) == 0) {
        digits = m2 >> sh;
        e10 = 0;
    } else {
        shortest(mant, bexp, &digits, &e10);
    }
    while (digits % 10 == 0) {
        digits /= 10;
        e10++;
    }
    /* the digits, two at a time from the right (half the divisions: a results file is
     * mostly numbers, and this loop was a third of formatting one) */
    static const char pairs[201] = "00010203040506070809101112131415161718192021222324"
                                   "25262728293031323334353637383940414243444546474849"
                                   "50515253545556575859606162636465666768697071727374"
                                   "75767778798081828384858687888990919293949596979899";
    char d[20];
    int nd = 0;
    uint64_t v = digits;
    while (v >= 100) {
        const unsigned r = (unsigned)(v % 100);
        v /= 100;
        nd += 2;
        memcpy(d + 20 - nd, pairs + 2 * r, 2);
    }
    if (v >= 10) {
        nd += 2;
        memcpy(d + 20 - nd, pairs + 2 * v, 2);
    } else {
        d[19 - nd++] = (char)('0' + v);
    }
    const char *dig = d + 20 - nd;
    const int X = e10 + nd - 1; /* decimal exponent of the first digit */
    const int P = nd > 15 ? nd : 15;
    if (X < -4 || X >= P) {
        *p++ = dig[0];
        if (nd > 1) {
            *p++ = '.';
            memcpy(p, dig + 1, (size_t)nd - 1);
            p += nd - 1;
        }
        *p++ = 'e';
        int ax = X;
        if (ax < 0) {
            *p++ = '-';
            ax = -ax;
        } else {
            *p++ = '+';
        }
        if (ax >= 100) {
            *p++ = (char)('0' + ax / 100);
            ax %= 100;
            *p++ = (char)('0' + ax / 10);
        } else {
            *p++ = (char)('0' + ax / 10);
        }
        *p++ = (char)('0' + ax % 10);
    } else if (X >= 0) {
        if (nd <= X + 1) {
            memcpy(p, dig, (size_t)nd);
            p += nd;
            for (int k = nd; k <= X; k++)
                *p++ = '0';
        } else {
            memcpy(p, dig, (size_t)X + 1);
            p += X + 1;
            *p++ = '.';
            memcpy(p, dig + X + 1, (size_t)(nd - X - 1));
            p += nd - X - 1;
        }
    } else {
        *p++ = '0';
        *p++ = '.';
        for (int k = 0; k < -X - 1; k++)
            *p++ = '0';
        memcpy(p, dig, (size_t)nd);
        p += nd;
    }
    *p = '\0';
    return (size_t)(p - buf);
}

/* ------------------------------------------------------------- buffered output ---- */

void hl_wb_flush(hl_wbuf *w)
{
    if (w->n && !w->err) {
        if (fwrite(w->buf, 1, w->n, w->f) != w->n)
            w->err = errno ? errno : EIO;
    }
    w->n = 0;
}

void hl_wb_put(hl_wbuf *w, const char *s, size_t n)
{
    if (n > sizeof w->buf - w->n) {
        hl_wb_flush(w);
        if (n > sizeof w->buf) {
            if (!w->err && fwrite(s, 1, n, w->f) != n)
                w->err = errno ? errno : EIO;
            return;
        }
    }
    memcpy(w->buf + w->n, s, n);
    w->n += n;
}

void hl_wb_num(hl_wbuf *w, double x, int json)
{
    if (sizeof w->buf - w->n < HL_NUM_MAX)
        hl_wb_flush(w);
    if (json && x == 0 && signbit(x)) {
        /* "-0" reads back as the integer 0 in readers that keep integers apart (Python's
         * json): "-0.0" is a negative zero for every reader */
        memcpy(w->buf + w->n, "-0.0", 4);
        w->n += 4;
        return;
    }
    if (isfinite(x)) {
        w->n += hl_num_format(x, w->buf + w->n);
        return;
    }
    /* JSON has no such numbers; CSV readers (Python's float, strtod, spreadsheets) take
     * these spellings. Every NaN is "nan", whatever its sign bit. */
    const char *s = json ? "null" : isnan(x) ? "nan" : x > 0 ? "inf" : "-inf";
    size_t n = strlen(s);
    memcpy(w->buf + w->n, s, n);
    w->n += n;
}
