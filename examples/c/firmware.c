/* A C firmware image's use of bluegrid: 256 LDBN points of a 16x16 window
   at a seeded origin (Latin: aligned), with the firmware-sized fill, into a
   static buffer. No libc, no heap. .ci/c-firmware builds it for Cortex-M4F
   against the no_std staticlib and prints its size. */
#include "bluegrid.h"

static float points[256][2];

int bluegrid_demo(void) {
    BluegridWindow w;
    size_t n = 0;
    if (bluegrid_window_random(42, 16, 16, true, &w) != BLUEGRID_STATUS_OK) {
        return -1;
    }
    if (bluegrid_ldbn_fill_compact(BLUEGRID_PROFILE_LDBN_BALANCED64, w.x0, w.y0, w.width, w.height, &points[0][0], 256,
                                   &n) != BLUEGRID_STATUS_OK) {
        return -1;
    }
    return (int)n;
}

/* The image's entry: run the demo, then park. */
void _start(void) {
    volatile int n = bluegrid_demo();
    (void)n;
    for (;;) {
    }
}
