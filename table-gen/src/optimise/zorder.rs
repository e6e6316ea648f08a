//! The pixel order of a screen tile, optimised for the error a renderer
//! sees (issue 27).
//!
//! A tile of 2^L × 2^L pixels orders its pixels by their Morton index with
//! each base-4 digit permuted by its node's permutation (one of 24), so
//! every aligned 2^k × 2^k block of pixels holds an aligned block of
//! consecutive sample indices, a (0, 2k + m, 2)-net at 2^m spp, as in
//! ZSobol (Ahmed & Wonka 2020). There the permutations come from a hash;
//! here each is chosen to minimise the blurred error images of a training
//! set of random edges at several sample counts, on the torus.
//!
//! The energy of one error image E is ‖G ∗ E‖² = ⟨E, A ∗ E⟩ with G the
//! σ = 2 px Gaussian and A = G ∗ G (periodised on the tile); a change δ on
//! a pixel set S costs 2⟨δ, A ∗ E⟩ + ⟨δ, A ∗ δ⟩, so a candidate is priced
//! from the kept C = A ∗ E on S alone, and C is updated on acceptance.

use crate::analysis::screen::{self, Edge};
use bluegrid::parts::{owen_scramble, splitmix64};
use rayon::prelude::*;

/// The 24 permutations of 0..4, lexicographic (0 is the identity).
pub const PERMUTATIONS: [[u8; 4]; 24] = screen::PERMUTATIONS;

/// A tile's node permutations: level ℓ = 1..=L (1 permutes the lowest
/// digit) has 4^(L−ℓ) nodes, stored level 1 first, a node numbered by the
/// Morton digits above its own.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tile {
    /// L: the tile is 2^L pixels a side.
    pub levels: u32,
    /// One permutation number (0..24) per node.
    pub perms: Vec<u8>,
}

impl Tile {
    /// Every node's permutation drawn from a hash of `seed` (ZSobol's
    /// random digit permutations).
    pub fn hashed(levels: u32, seed: u64) -> Tile {
        let perms = (0..node_count(levels) as u64).map(|k| (splitmix64(seed ^ splitmix64(k)) % 24) as u8).collect();
        Tile { levels, perms }
    }

    /// The permuted local index of the pixel with local Morton index m.
    pub fn local(&self, m: u32) -> u32 {
        let mut v = 0;
        for l in 1..=self.levels {
            let d = (m >> (2 * (l - 1))) & 3;
            let n = level_offset(self.levels, l) + (m >> (2 * l)) as usize;
            v |= u32::from(PERMUTATIONS[self.perms[n] as usize][d as usize]) << (2 * (l - 1));
        }
        v
    }

    /// The order as the runtime reads it: local index of pixel (x, y) at
    /// y·2^L + x.
    pub fn order(&self) -> Vec<u16> {
        let side = 1usize << self.levels;
        let mut out = vec![0u16; side * side];
        for m in 0..(side * side) as u32 {
            let (x, y) = pixel_of_morton(m);
            out[y * side + x] = self.local(m) as u16;
        }
        out
    }
}

/// The candidate of `priced` (energy change, candidate) that lowers the
/// energy most, ties to the lower candidate, if it beats rounding against
/// `energy` (so a sweep ends): (candidate, change).
pub fn best_move(priced: impl ParallelIterator<Item = (f64, usize)>, energy: f64) -> Option<(usize, f64)> {
    let best = priced.reduce(|| (0.0, usize::MAX), |a, b| if b.0 < a.0 || (b.0 == a.0 && b.1 < a.1) { b } else { a });
    (best.1 != usize::MAX && best.0 < -1e-12 * energy.abs()).then_some((best.1, best.0))
}

/// Nodes of a tile of L levels: (4^L − 1) / 3.
pub fn node_count(levels: u32) -> usize {
    ((1usize << (2 * levels)) - 1) / 3
}

/// The first node of level `l`.
pub fn level_offset(levels: u32, l: u32) -> usize {
    (1..l).map(|i| 1usize << (2 * (levels - i))).sum()
}

/// The pixel (x, y) of local Morton index m (x in the even bits).
pub fn pixel_of_morton(m: u32) -> (usize, usize) {
    let (mut x, mut y) = (0, 0);
    for b in 0..16 {
        x |= ((m >> (2 * b)) & 1) << b;
        y |= ((m >> (2 * b + 1)) & 1) << b;
    }
    (x as usize, y as usize)
}

/// The point of tile sample `lo` (local index · spp + sample) under
/// `keys`, 32-bit fixed point, as `bluegrid::pixel::ScreenSampler` makes
/// it with the fine bits (tile ordinal, frame) zero: Sobol' dimensions 0
/// and 1, Owen-scrambled.
pub fn point(lo: u32, keys: [u32; 2]) -> [u32; 2] {
    let s = screen::sobol2(u64::from(lo));
    [owen_scramble(s[0], keys[0]), owen_scramble(s[1], keys[1])]
}

/// What the optimiser minimises over.
#[derive(Clone, Debug)]
pub struct Setup {
    /// L.
    pub levels: u32,
    /// Sample counts, each a power of two; each weighs the same (its
    /// energy is 1 at the start).
    pub spps: Vec<u32>,
    /// The training edges.
    pub edges: Vec<Edge>,
    /// The scramble keys (x, y).
    pub keys: [u32; 2],
}

/// The optimiser's state.
pub struct State {
    side: usize,
    /// Values per pixel: spps × edges.
    width: usize,
    /// err[v·width + sk]: the weighted error of local index v at count s
    /// on edge k.
    err: Vec<f64>,
    /// The error of each pixel (row-major), `width` values each.
    e: Vec<f64>,
    /// A ∗ E.
    c: Vec<f64>,
    torus: Torus,
    /// The tile.
    pub tile: Tile,
    /// Current energy: Σ ⟨E, A ∗ E⟩ over counts and edges.
    pub energy: f64,
}

/// A = G ∗ G for the σ = 2 px Gaussian, on offsets |dx|, |dy| ≤ r.
fn a_window(radius: i64) -> Vec<f64> {
    let g = screen::gaussian_kernel(2.0);
    let r = (g.len() / 2) as i64;
    let auto = |d: i64| -> f64 {
        (-r..=r).filter(|t| (t + d).abs() <= r).map(|t| g[(t + r) as usize] * g[(t + d + r) as usize]).sum()
    };
    let n = (2 * radius + 1) as usize;
    let mut a = vec![0.0; n * n];
    for dy in -radius..=radius {
        for dx in -radius..=radius {
            a[((dy + radius) as usize) * n + (dx + radius) as usize] = auto(dx) * auto(dy);
        }
    }
    a
}

/// A = G ∗ G periodised on a torus of `side` pixels: the blur's
/// autocorrelation, through which ‖G ∗ E‖² = ⟨E, A ∗ E⟩.
pub struct Torus {
    side: usize,
    /// A by offset (row-major).
    a: Vec<f64>,
    /// The offsets (dx, dy) where A is not 0, with its value.
    taps: Vec<(i64, i64, f64)>,
}

impl Torus {
    /// A for the σ = 2 px Gaussian on a torus of `side` pixels.
    pub fn new(side: usize) -> Torus {
        let n = side * side;
        // A's support: 4σ of G ∗ G (σ√2) and a little more.
        let radius = 12i64;
        let win = a_window(radius);
        let w = (2 * radius + 1) as usize;
        let mut a = vec![0.0; n];
        for dy in -radius..=radius {
            for dx in -radius..=radius {
                let t = dy.rem_euclid(side as i64) as usize * side + dx.rem_euclid(side as i64) as usize;
                a[t] += win[(dy + radius) as usize * w + (dx + radius) as usize];
            }
        }
        let taps = (0..n).filter(|&t| a[t] != 0.0).map(|t| ((t % side) as i64, (t / side) as i64, a[t])).collect();
        Torus { side, a, taps }
    }

    /// A at offset (dx, dy).
    pub fn a_at(&self, dx: i64, dy: i64) -> f64 {
        let s = self.side as i64;
        self.a[(dy.rem_euclid(s) * s + dx.rem_euclid(s)) as usize]
    }

    /// A ∗ E for an image of `width` values per pixel (row-major).
    pub fn convolve(&self, e: &[f64], width: usize) -> Vec<f64> {
        let side = self.side;
        let taps = &self.taps;
        (0..side * side)
            .into_par_iter()
            .flat_map_iter(|p| {
                let (x, y) = ((p % side) as i64, (p / side) as i64);
                let mut acc = vec![0.0; width];
                for &(dx, dy, a) in taps {
                    let q =
                        ((y + dy).rem_euclid(side as i64) as usize) * side + (x + dx).rem_euclid(side as i64) as usize;
                    for (o, ev) in acc.iter_mut().zip(&e[q * width..(q + 1) * width]) {
                        *o += a * ev;
                    }
                }
                acc
            })
            .collect()
    }

    /// [`Torus::add_at`], its rows in parallel (the same sums).
    pub fn add_at_par(&self, c: &mut [f64], width: usize, p: usize, d: &[f64]) {
        let s = self.side as i64;
        let (x, y) = ((p as i64) % s, (p as i64) / s);
        c.par_chunks_mut(width).enumerate().for_each(|(q, row)| {
            let a = self.a_at(q as i64 % s - x, q as i64 / s - y);
            if a != 0.0 {
                for (o, dv) in row.iter_mut().zip(d) {
                    *o += a * dv;
                }
            }
        });
    }

    /// Adds A ∗ δ to `c` for a change `d` of pixel `p` (A is symmetric).
    pub fn add_at(&self, c: &mut [f64], width: usize, p: usize, d: &[f64]) {
        let s = self.side as i64;
        let (x, y) = ((p as i64) % s, (p as i64) / s);
        for &(dx, dy, a) in &self.taps {
            let q = ((y + dy).rem_euclid(s) * s + (x + dx).rem_euclid(s)) as usize;
            for (o, dv) in c[q * width..][..width].iter_mut().zip(d) {
                *o += a * dv;
            }
        }
    }
}

impl State {
    /// The state of `tile` under `setup`.
    pub fn new(setup: &Setup, tile: Tile) -> State {
        let side = 1usize << setup.levels;
        let n = side * side;
        let k = setup.edges.len();
        let width = setup.spps.len() * k;
        let truth: Vec<f64> = setup.edges.iter().map(Edge::truth).collect();
        let mut err = vec![0.0; n * width];
        err.par_chunks_mut(width).enumerate().for_each(|(v, row)| {
            for (si, &s) in setup.spps.iter().enumerate() {
                let pts: Vec<[f64; 2]> = (0..s)
                    .map(|j| point(v as u32 * s + j, setup.keys).map(|u| f64::from(u) / 4_294_967_296.0))
                    .collect();
                for (ki, e) in setup.edges.iter().enumerate() {
                    row[si * k + ki] = pts.iter().map(|p| e.at(*p)).sum::<f64>() / f64::from(s) - truth[ki];
                }
            }
        });
        let torus = Torus::new(side);
        let mut st =
            State { side, width, err, e: vec![0.0; n * width], c: vec![0.0; n * width], torus, tile, energy: 0.0 };
        st.rebuild();
        // Every count weighs the same at the start: its columns scaled so
        // its energy is 1 (a blue sampler's error falls faster than white
        // noise's with the count, so raw energies would let 1 spp rule).
        let per = st.energy_by_count(setup.spps.len());
        for v in 0..n {
            for i in 0..width {
                st.err[v * width + i] /= per[i / k].max(f64::MIN_POSITIVE).sqrt();
            }
        }
        st.rebuild();
        st
    }

    /// The energy of each count's columns.
    fn energy_by_count(&self, counts: usize) -> Vec<f64> {
        let group = self.width / counts;
        let mut per = vec![0.0; counts];
        for (i, (e, c)) in self.e.iter().zip(&self.c).enumerate() {
            per[(i % self.width) / group] += e * c;
        }
        per
    }

    /// E and C from the tile, and the energy, from scratch.
    pub fn rebuild(&mut self) {
        let (side, width) = (self.side, self.width);
        let n = side * side;
        for m in 0..n as u32 {
            let (x, y) = pixel_of_morton(m);
            let v = self.tile.local(m) as usize;
            let p = y * side + x;
            self.e[p * width..(p + 1) * width].copy_from_slice(&self.err[v * width..][..width]);
        }
        self.c = self.torus.convolve(&self.e, width);
        self.energy = self.e.iter().zip(&self.c).map(|(a, b)| a * b).sum();
    }

    /// The pixels (row-major) of node `node` at level `l`, with their local
    /// Morton index and digit at that level.
    fn subtree(&self, l: u32, node: usize) -> Vec<(usize, u32, u32)> {
        let base = (node as u32) << (2 * l);
        (0..1u32 << (2 * l))
            .map(|low| {
                let m = base | low;
                let (x, y) = pixel_of_morton(m);
                (y * self.side + x, m, (m >> (2 * (l - 1))) & 3)
            })
            .collect()
    }

    /// The energy change of giving node `node` of level `l` permutation
    /// `perm`; `pair_term` false drops ⟨δ, A ∗ δ⟩ (the tests' control).
    fn delta(&self, l: u32, node: usize, perm: u8, px: &[(usize, u32, u32)], pair_term: bool) -> f64 {
        let width = self.width;
        let cur = self.tile.perms[level_offset(self.tile.levels, l) + node];
        let shift = 2 * (l - 1);
        let (old, new) = (&PERMUTATIONS[cur as usize], &PERMUTATIONS[perm as usize]);
        let deltas: Vec<(usize, Vec<f64>)> = px
            .iter()
            .filter(|(_, _, d)| old[*d as usize] != new[*d as usize])
            .map(|&(p, m, d)| {
                let v = self.tile.local(m);
                let v2 = (v & !(3 << shift)) | (u32::from(new[d as usize]) << shift);
                let (ev, ep) = (&self.err[v2 as usize * width..][..width], &self.e[p * width..][..width]);
                (p, ev.iter().zip(ep).map(|(a, b)| a - b).collect())
            })
            .collect();
        let mut total = 0.0;
        for (p, d) in &deltas {
            total += 2.0 * d.iter().zip(&self.c[p * width..][..width]).map(|(a, b)| a * b).sum::<f64>();
        }
        if !pair_term {
            return total;
        }
        let s = self.side;
        for (i, (p, dp)) in deltas.iter().enumerate() {
            for (q, dq) in &deltas[i..] {
                let a = self.torus.a_at((q % s) as i64 - (p % s) as i64, (q / s) as i64 - (p / s) as i64);
                if a == 0.0 {
                    continue;
                }
                let f = if p == q { 1.0 } else { 2.0 };
                total += f * a * dp.iter().zip(dq).map(|(x, y)| x * y).sum::<f64>();
            }
        }
        total
    }

    /// Gives node `node` of level `l` permutation `perm`, updating E, C and
    /// the energy by `delta`.
    fn apply(&mut self, l: u32, node: usize, perm: u8, delta: f64) {
        let width = self.width;
        let px = self.subtree(l, node);
        self.tile.perms[level_offset(self.tile.levels, l) + node] = perm;
        for &(p, m, _) in &px {
            let v = self.tile.local(m) as usize;
            let d: Vec<f64> =
                self.err[v * width..][..width].iter().zip(&self.e[p * width..][..width]).map(|(a, b)| a - b).collect();
            if d.iter().all(|x| *x == 0.0) {
                continue;
            }
            self.e[p * width..][..width].copy_from_slice(&self.err[v * width..][..width]);
            self.torus.add_at(&mut self.c, width, p, &d);
        }
        self.energy += delta;
    }

    /// One sweep: every node, coarsest level first, takes its best of the
    /// 24 permutations (ties to the lower number). Calls `tick` after each
    /// node; returns the nodes changed.
    pub fn sweep(&mut self, mut tick: impl FnMut()) -> usize {
        let mut moves = 0;
        for l in (1..=self.tile.levels).rev() {
            for node in 0..1usize << (2 * (self.tile.levels - l)) {
                let px = self.subtree(l, node);
                let priced = (0..24u8).into_par_iter().map(|perm| (self.delta(l, node, perm, &px, true), perm.into()));
                if let Some((perm, delta)) = best_move(priced, self.energy) {
                    self.apply(l, node, perm as u8, delta);
                    moves += 1;
                }
                tick();
            }
        }
        moves
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> Setup {
        Setup { levels: 3, spps: vec![1, 4], edges: Edge::random(12, 5), keys: [0x1234_5678, 0x9abc_def1] }
    }

    /// The order is a bijection of the local indices, and every aligned
    /// 2^k × 2^k block of pixels holds one aligned block of 4^k of them.
    #[test]
    fn orders_are_hierarchical_bijections() {
        let t = Tile::hashed(4, 9);
        let order = t.order();
        let mut seen = order.clone();
        seen.sort_unstable();
        assert!(seen.iter().enumerate().all(|(i, &v)| i == v as usize));
        for k in 1..=4 {
            for by in 0..16 >> k {
                for bx in 0..16 >> k {
                    let block: Vec<u16> = (0..1 << (2 * k))
                        .map(|i| order[((by << k) + (i >> k)) * 16 + (bx << k) + (i & ((1 << k) - 1))])
                        .collect();
                    let lo = block.iter().min().unwrap() >> (2 * k);
                    assert!(block.iter().all(|v| v >> (2 * k) == lo), "block {bx},{by} at k = {k}");
                }
            }
        }
    }

    /// The energy kept by increments equals the energy rebuilt from scratch
    /// after sweeps; the same increments without the pair term (the
    /// control) drift from it.
    #[test]
    fn incremental_energy_is_the_rebuilt_energy() {
        let setup = small();
        let mut st = State::new(&setup, Tile::hashed(3, 2));
        let start = st.energy;
        // The control: the first node's best move, priced without ⟨δ, A ∗ δ⟩.
        let px = st.subtree(1, 0);
        let (full, partial) = (1..24u8)
            .map(|p| (st.delta(1, 0, p, &px, true), st.delta(1, 0, p, &px, false)))
            .fold((0.0f64, 0.0f64), |acc, (f, p)| if (f - p).abs() > (acc.0 - acc.1).abs() { (f, p) } else { acc });
        assert!((full - partial).abs() > 1e-6 * start, "the pair term never mattered");
        let moves = st.sweep(|| {}) + st.sweep(|| {});
        assert!(moves > 0);
        let kept = st.energy;
        st.rebuild();
        assert!((kept - st.energy).abs() < 1e-9 * st.energy, "kept {kept}, rebuilt {}", st.energy);
        assert!(st.energy < start, "no descent: {start} to {}", st.energy);
    }

    /// Same setup and start, same tile, bit for bit.
    #[test]
    fn sweeps_are_deterministic() {
        let run = || {
            let mut st = State::new(&small(), Tile::hashed(3, 4));
            st.sweep(|| {});
            st.tile
        };
        assert_eq!(run(), run());
    }
}
