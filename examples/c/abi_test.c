/* The C ABI under AddressSanitizer and UBSan, as C callers misuse it: null
   pointers, short buffers, bad enums and profile numbers, handles not
   initialised. Every call must return a status and touch nothing past the
   buffers it was given. CI builds it with -fsanitize=address,undefined. */
#include "bluegrid.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;
#define CHECK(cond)                                                                                                    \
    do {                                                                                                               \
        if (!(cond)) {                                                                                                 \
            fprintf(stderr, "%s:%d: %s\n", __FILE__, __LINE__, #cond);                                                 \
            failures++;                                                                                                \
        }                                                                                                              \
    } while (0)

int main(int argc, char **argv) {
    const uint32_t p = BLUEGRID_PROFILE_LDBN_BALANCED;
    size_t n = 0;
    if (argc > 1 && strcmp(argv[1], "--control") == 0) {
        /* The negative control: a caller that lies about its capacity. The
           sanitizer must stop this run (CI expects it to fail). */
        float *small = malloc(2 * sizeof(float));
        bluegrid_ldbn_fill(p, 0, 0, 4, 4, small, 16, &n);
        free(small);
        return 0;
    }
    /* Null pointers. */
    CHECK(bluegrid_ldbn_fill(p, 0, 0, 4, 4, NULL, 16, &n) == BLUEGRID_STATUS_NULL_POINTER);
    CHECK(bluegrid_ldbn_point(p, 0, 0, 4, 4, 0, 0, NULL) == BLUEGRID_STATUS_NULL_POINTER);
    CHECK(bluegrid_window_random(1, 4, 4, false, NULL) == BLUEGRID_STATUS_NULL_POINTER);
    CHECK(bluegrid_pixel_sampler_init(NULL, p, 4, 4, 1, 0, 0) == BLUEGRID_STATUS_NULL_POINTER);
    CHECK(bluegrid_scatter(p, 0, 0, 1, 1, 0.1, 0, NULL, 0, NULL) == BLUEGRID_STATUS_NULL_POINTER);
    /* Short buffers: an exact-size heap block, so a write past it is an ASan error. */
    float *xy = malloc(7 * 2 * sizeof(float));
    CHECK(bluegrid_ldbn_fill(p, 3, 4, 10, 10, xy, 7, &n) == BLUEGRID_STATUS_BUFFER_TOO_SHORT && n == 100);
    CHECK(bluegrid_ldbn_fill_compact(p, 3, 4, 10, 10, xy, 7, &n) == BLUEGRID_STATUS_BUFFER_TOO_SHORT && n == 100);
    CHECK(bluegrid_aa_fill(BLUEGRID_PROFILE_AA_FPO, 0, 0, 300, 300, xy, 7, &n) == BLUEGRID_STATUS_BUFFER_TOO_SHORT);
    CHECK(bluegrid_art_fill_uniform(BLUEGRID_PROFILE_ART_LLOYDFPO, 0, 0, 10, 10, xy, 7, &n) ==
          BLUEGRID_STATUS_BUFFER_TOO_SHORT);
    free(xy);
    double *world = malloc(3 * 2 * sizeof(double));
    CHECK(bluegrid_scatter(p, 0, 0, 30, 30, 1.0, 1, world, 3, &n) == BLUEGRID_STATUS_BUFFER_TOO_SHORT && n > 300);
    free(world);
    /* Count first, then allocate: every point, and the exact count. */
    CHECK(bluegrid_scatter(p, -5, -5, 20, 20, 1.5, 9, NULL, 0, &n) == BLUEGRID_STATUS_BUFFER_TOO_SHORT);
    size_t bound = n;
    world = malloc(bound * 2 * sizeof(double));
    CHECK(bluegrid_scatter(p, -5, -5, 20, 20, 1.5, 9, world, bound, &n) == BLUEGRID_STATUS_OK && n <= bound && n > 0);
    free(world);
    /* Bad enums and numbers. */
    float out[3];
    CHECK(bluegrid_ldbn_point(9999, 0, 0, 4, 4, 0, 0, out) == BLUEGRID_STATUS_UNKNOWN_PROFILE);
    CHECK(bluegrid_ldbn_point(BLUEGRID_PROFILE_AA_FPO, 0, 0, 4, 4, 0, 0, out) == BLUEGRID_STATUS_WRONG_SAMPLER);
    CHECK(bluegrid_warp(77, 0.5f, 0.5f, out) == BLUEGRID_STATUS_OUT_OF_RANGE);
    CHECK(bluegrid_ldbn_fill(p, 0, 0, 0, 4, NULL, 0, &n) == BLUEGRID_STATUS_BAD_WINDOW);
    CHECK(bluegrid_scatter(p, 0, 0, 1, 1, 1e-310, 0, NULL, 0, &n) == BLUEGRID_STATUS_BAD_SPACING);
    CHECK(bluegrid_scatter(p, 0, 0, 1, 1, NAN, 0, NULL, 0, &n) == BLUEGRID_STATUS_BAD_SPACING);
    CHECK(strcmp(bluegrid_status_message(-5), "unknown status") == 0);
    /* Handles: garbage is refused; a made one samples, from a copy too. */
    BluegridPixelSampler h;
    memset(&h, 0xab, sizeof h);
    CHECK(bluegrid_pixel_sampler_sample_2d(&h, 0, 0, 0, 0, out) == BLUEGRID_STATUS_BAD_HANDLE);
    CHECK(bluegrid_pixel_sampler_init(&h, p, 64, 64, 16, 3, 0) == BLUEGRID_STATUS_OK);
    BluegridPixelSampler copy = h;
    float direct[2];
    CHECK(bluegrid_pixel_sampler_sample_2d(&copy, 5, 6, 7, 1, out) == BLUEGRID_STATUS_OK);
    CHECK(bluegrid_pixel_sample_2d(p, 64, 64, 16, 3, 0, 5, 6, 7, 1, direct) == BLUEGRID_STATUS_OK);
    CHECK(out[0] == direct[0] && out[1] == direct[1]);
    CHECK(bluegrid_pixel_sampler_sample_2d(&h, 64, 0, 0, 0, out) == BLUEGRID_STATUS_OUT_OF_RANGE);
    /* Warps. */
    CHECK(bluegrid_warp(BLUEGRID_WARP_SPHERE_UNIFORM, 0.3f, 0.7f, out) == BLUEGRID_STATUS_OK);
    CHECK(fabsf(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] - 1.0f) < 1e-5f);
    if (failures) {
        fprintf(stderr, "%d failures\n", failures);
        return 1;
    }
    puts("abi_test: every misuse is a status; no sanitizer report");
    return 0;
}
