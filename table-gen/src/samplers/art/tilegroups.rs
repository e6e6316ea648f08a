//! What post-ranking optimisation and multi-class ART share: an optimiser
//! over the torus of tiles in which every tile holds items of its ID pair,
//! each item confined to its tile and moving with all its instances, kept
//! in step with a table of in-tile locations.

use super::*;
use crate::optimise::Optimiser;

/// The optimiser and, per group, the location it mirrors and one instance.
pub(crate) struct TileGroups {
    /// The optimiser (cells: the tiles; groups: the items).
    pub o: Optimiser,
    /// Per group id, in order: (location index, instance index).
    first: Vec<(usize, usize)>,
    period: usize,
}

impl TileGroups {
    /// Every tile of `env`'s torus holds, for each `(group, location)` of
    /// `items(pair)`, a point at `loc[location]` in the tile; instances of a
    /// group move together. Every ID pair must hold a tile of the torus.
    pub fn new(
        env: &Environment,
        loc: &[[f64; 2]],
        items: impl Fn(usize) -> Vec<(usize, usize)>,
    ) -> Result<TileGroups, String> {
        let period = env.col.len();
        let s = 1.0 / period as f64;
        let (mut pts, mut cells, mut group) = (Vec::new(), Vec::new(), Vec::new());
        let mut first: Vec<Option<(usize, usize)>> = Vec::new();
        let mut seen = vec![false; env.per_axis() * env.per_axis()];
        for y in 0..period {
            for x in 0..period {
                let p = env.pair(env.col[x], env.col[y]);
                seen[p] = true;
                for (g, at) in items(p) {
                    if first.len() <= g {
                        first.resize(g + 1, None);
                    }
                    first[g].get_or_insert((at, pts.len()));
                    let u = loc[at];
                    pts.push([(x as f64 + u[0]) * s, (y as f64 + u[1]) * s]);
                    cells.push([[x as f64 * s, y as f64 * s], [(x + 1) as f64 * s, (y + 1) as f64 * s]]);
                    group.push(g as u32);
                }
            }
        }
        if seen.contains(&false) {
            return Err("some ID pair holds no tile of the torus".into());
        }
        // Group ids may skip (one class of several): those groups stay empty.
        let first: Vec<(usize, usize)> = first.into_iter().flatten().collect();
        let o = Optimiser::new(&pts)
            .map_err(|e| e.to_string())?
            .with_cells(cells)
            .map_err(|e| e.to_string())?
            .with_groups(&group)
            .map_err(|e| e.to_string())?;
        Ok(TileGroups { o, first, period })
    }

    /// Instance i's position in its tile (points never leave their tiles).
    fn in_tile(&self, i: usize) -> [f64; 2] {
        let q = self.o.positions()[i];
        let p = self.period as f64;
        let t = |v: f64| (v * p).floor().clamp(0.0, p - 1.0);
        [q[0] * p - t(q[0]), q[1] * p - t(q[1])]
    }

    /// Copies the optimiser's positions into `loc`.
    pub fn read(&self, loc: &mut [[f64; 2]]) {
        for &(at, i) in &self.first {
            loc[at] = self.in_tile(i);
        }
    }

    /// Moves every group to `loc` (a move that would leave a tile is
    /// refused; [`TileGroups::read`] then reports where it stayed).
    pub fn write(&mut self, loc: &[[f64; 2]]) {
        let s = 1.0 / self.period as f64;
        for &(at, i) in &self.first {
            let (now, want) = (self.in_tile(i), loc[at]);
            self.o.shift(i, [(want[0] - now[0]) * s, (want[1] - now[1]) * s]);
        }
    }
}
