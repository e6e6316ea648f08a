/* The 4,096 points of the default LDBN table's 64×64 window at the origin,
 * one "x y" per line: exactly what `table-gen points ldbn --n 4096` prints.
 *
 * Build and run (from the repository root):
 *   cargo build --release -p bluegrid-c
 *   cc -std=c99 -O2 -Wall -Wextra -Werror -Iinclude examples/c/points.c \
 *      target/release/libbluegrid_c.a -lm -lpthread -ldl -o target/points
 *   target/points > points.txt
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bluegrid.h"

/* Prints v >= 0 as Rust's `{}` prints an f64: the fewest significant
 * digits that read back as v, in positional notation ("0.000123", never
 * "1.23e-4"). */
static void print_shortest(double v) {
    char buf[40];
    int p;
    if (v == 0.0) {
        fputs("0", stdout);
        return;
    }
    for (p = 1; p <= 17; p++) {
        snprintf(buf, sizeof buf, "%.*e", p - 1, v);
        if (strtod(buf, NULL) == v) break;
    }
    /* buf is "d.ddde±xx": gather the digits and the decimal exponent. */
    char digits[20];
    int nd = 0;
    const char *c = buf;
    for (; *c != 'e'; c++)
        if (*c != '.') digits[nd++] = *c;
    int e = atoi(c + 1); /* v = 0.d₁d₂… × 10^(e+1) */
    if (e < 0) {
        fputs("0.", stdout);
        for (int k = 0; k < -e - 1; k++) putchar('0');
        fwrite(digits, 1, (size_t)nd, stdout);
    } else {
        for (int k = 0; k <= e; k++) putchar(k < nd ? digits[k] : '0');
        if (nd > e + 1) {
            putchar('.');
            fwrite(digits + e + 1, 1, (size_t)(nd - e - 1), stdout);
        }
    }
}

int main(void) {
    enum { SIDE = 64 };
    static float xy[2 * SIDE * SIDE];
    size_t count = 0;
    BluegridStatus s = bluegrid_ldbn_fill(BLUEGRID_PROFILE_LDBN_BALANCED, 0, 0, SIDE, SIDE, xy, SIDE * SIDE, &count);
    if (s != BLUEGRID_STATUS_OK) {
        fprintf(stderr, "points: %s\n", bluegrid_status_message(s));
        return 1;
    }
    for (size_t i = 0; i < count; i++) {
        print_shortest((double)xy[2 * i]);
        putchar(' ');
        print_shortest((double)xy[2 * i + 1]);
        putchar('\n');
    }
    return 0;
}
