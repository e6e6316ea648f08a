//! A firmware-style consumer of bluegrid: no std, no alloc, abort on panic,
//! and only the two table profiles it names.
#![no_std]

use bluegrid::aa::{AaWindow, FPO16};
use bluegrid::ldbn::{Window, PUSHPULL};

// Only `ldbn-pushpull` and `aa-fpo16` were requested: nothing else may be
// compiled in.
const _: () = assert!(bluegrid::tables::COMPILED_TABLES.len() == 2);

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// One LDBN point of a 64×64 window, as firmware would call it.
#[no_mangle]
pub extern "C" fn bluegrid_ldbn(i: u32, j: u32, out: &mut [f32; 2]) {
    if let Ok(w) = Window::new([0, 0], 64) {
        *out = PUSHPULL.point_f32(&w, i, j);
    }
}

/// One coordinate of the base-2 radical inverse.
#[no_mangle]
pub extern "C" fn bluegrid_radical_inverse(i: u32) -> f32 {
    bluegrid::parts::to_f32(bluegrid::parts::van_der_corput(i))
}

/// Scatters objects over a 64×64 patch of an unbounded world at grid
/// origin (x, y) with the smallest AA table (1.7 KB); returns the count.
#[no_mangle]
pub extern "C" fn bluegrid_aa_patch(x: i64, y: i64, out: &mut [[f32; 2]; 512]) -> usize {
    match AaWindow::new([x, y], [64, 64]) {
        Ok(w) => FPO16.fill_unit_f32(&w, out),
        Err(_) => 0,
    }
}
