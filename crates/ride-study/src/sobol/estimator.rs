//! The estimators of [`super`] as sums of tabulated per-row terms, and the bootstrap over them.
//!
//! Per metric, [`Terms`] tabulates the `3 + 3k` terms of every row once (see the parent module's
//! "Computation"); a sample's estimates then need only the column sums of the table over the
//! sample's rows. A bootstrap resample draws `N` rows with replacement; as a row is drawn once on
//! average, its sums are taken as the design's sums, plus the table rows of the rows drawn `w ≥ 2`
//! times (`w − 1` times each), minus those of the rows not drawn: about `0.74 N` additions instead
//! of `N`. Each of the two corrections is summed in ascending row order ([`WAYS`] interleaved
//! partial sums, added up at the end), then `(design + extra) − missing`. Additions only (no
//! products with counts), each sum in an order fixed by the resample alone: the result is the same
//! whatever the thread count, the grouping and tiling below or the SIMD width (each lane is an
//! independent sum; no fused multiply-add is involved).
//!
//! Layout for speed: the table is split into blocks of [`LANES`] terms stored block-major (all rows
//! of block 0, then of block 1, …), so that the kernel keeps one block's sums in registers; rows are
//! taken in tiles of [`TILE_ROWS`], so that a block's tile is read from L1 by the
//! [`TASK_RESAMPLES`] resamples of a task. The kernel is compiled for the CPU's SIMD level (AVX2
//! where there is one) by `pulp`. Metrics are taken in groups whose tables fit [`TABLE_BUDGET`];
//! the resamples' row lists are kept for all groups when they fit [`DRAWS_BUDGET`], else drawn again
//! per group (the same rows: a resample's generator is seeded by its index).
use std::ops::Range;

use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;

use super::{Partial, SobolIndex};

/// Terms per block of the table.
const LANES: usize = 8;
/// Resamples whose rows are drawn at once (their row lists take `4 N` bytes each).
const RESAMPLE_BLOCK: usize = 64;
/// Resamples one task sums for one metric.
const TASK_RESAMPLES: usize = 8;
/// Rows of a tile: a block's tile (`64 TILE_ROWS` bytes) stays in L1 while a task sums it.
const TILE_ROWS: usize = 256;
/// Interleaved partial sums per (resample, block) sum.
const WAYS: usize = 2;
/// Bytes of tables held at once (the metrics are taken in groups that fit; at least one).
const TABLE_BUDGET: usize = 4 << 20;
/// Seeds the resample generators (xor the design seed and the resample index).
const BOOTSTRAP_SEED: u64 = 0x5eed_0000_0000_0000;

/// One row of a block of the table, aligned to a cache line (64 bytes).
#[derive(Debug, Clone, Copy)]
#[repr(align(64))]
struct Line([f64; LANES]);

/// The per-row terms of one metric: `a, b, a² + b²`, then `b d_i, d_i, d_i²` for each parameter,
/// padded with zeros to whole blocks; block `c` of row `r` is `table[c n + r]`.
struct Terms {
    n: usize,
    k: usize,
    blocks: usize,
    table: Vec<Line>,
    /// The column sums over every row once, in row order.
    full: Vec<f64>,
    /// Every `y_A` and `y_B` is the same: all indices are 0.
    constant: bool,
}

/// Rows one task tabulates, for every metric of a group (they stay in cache meanwhile).
const BUILD_ROWS: usize = 256;

impl Terms {
    /// The tables of metrics `metrics`. One pass over the rows finds each metric's shift (the
    /// pooled mean, summed in row order) and whether it is constant; then tasks of [`BUILD_ROWS`]
    /// rows fill their slice of every table, reading each output row once.
    /// The tables are written into `reuse` (whose allocations are kept from group to group).
    fn group(part: &Partial, metrics: Range<usize>, reuse: &mut Vec<Terms>) {
        let m = part.metrics.len();
        let k = part.design.k();
        let n = part.outputs.len();
        let blocks = (3 + 3 * k).div_ceil(LANES);
        let (mut pooled, mut constant) = (vec![0.0; metrics.len()], vec![true; metrics.len()]);
        let first = &part.outputs[0];
        for row in &part.outputs {
            for (j, metric) in metrics.clone().enumerate() {
                let (ya, yb) = (row[metric], row[m + metric]);
                pooled[j] += ya;
                pooled[j] += yb;
                constant[j] &= ya == first[metric] && yb == first[metric];
            }
        }
        let shifts: Vec<f64> = pooled.iter().map(|p| p / (2 * n) as f64).collect();
        reuse.truncate(metrics.len());
        reuse.resize_with(metrics.len(), || Terms {
            n,
            k,
            blocks,
            table: Vec::new(),
            full: Vec::new(),
            constant: false,
        });
        for (terms, constant) in reuse.iter_mut().zip(constant) {
            // Every entry is written below (the padding lanes with zeros).
            terms.table.resize(blocks * n, Line([0.0; LANES]));
            terms.constant = constant;
        }
        // slices[task][j * blocks + c]: rows of task `task` in block `c` of metric `j`'s table.
        let tasks = n.div_ceil(BUILD_ROWS);
        let mut slices: Vec<Vec<&mut [Line]>> = (0..tasks)
            .map(|_| Vec::with_capacity(metrics.len() * blocks))
            .collect();
        for terms in reuse.iter_mut() {
            for block in terms.table.chunks_exact_mut(n) {
                for (task, rows) in block.chunks_mut(BUILD_ROWS).enumerate() {
                    slices[task].push(rows);
                }
            }
        }
        slices
            .into_par_iter()
            .enumerate()
            .for_each(|(task, mut out)| {
                let rows = &part.outputs[task * BUILD_ROWS..((task + 1) * BUILD_ROWS).min(n)];
                let mut t = vec![0.0; blocks * LANES];
                // Rows outer, metrics inner: an output row is read front to back.
                for (r, row) in rows.iter().enumerate() {
                    for (j, metric) in metrics.clone().enumerate() {
                        let y = |point: usize| row[point * m + metric];
                        let (ya, yb) = (y(0), y(1));
                        let (a, b) = (ya - shifts[j], yb - shifts[j]);
                        t[0] = a;
                        t[1] = b;
                        t[2] = a * a + b * b;
                        for i in 0..k {
                            let d = y(2 + i) - ya;
                            t[3 + 3 * i] = b * d;
                            t[4 + 3 * i] = d;
                            t[5 + 3 * i] = d * d;
                        }
                        for (c, lanes) in t.chunks_exact(LANES).enumerate() {
                            out[j * blocks + c][r].0.copy_from_slice(lanes);
                        }
                    }
                }
            });
        reuse.par_iter_mut().for_each(|terms| {
            terms.full = (0..blocks)
                .flat_map(|c| {
                    let mut acc = [0.0; LANES];
                    for t in terms.block(c) {
                        for l in 0..LANES {
                            acc[l] += t.0[l];
                        }
                    }
                    acc
                })
                .collect();
        });
    }

    fn block(&self, c: usize) -> &[Line] {
        &self.table[c * self.n..(c + 1) * self.n]
    }

    /// `(S_i, S_Ti)` of the whole design: every row once, in row order.
    fn point(&self) -> Vec<(f64, f64)> {
        self.estimates(&self.full)
    }

    /// `(S_i, S_Ti)` of each resample in `draws`.
    fn resampled(&self, draws: &[Resample]) -> Vec<Vec<(f64, f64)>> {
        let width = self.blocks * LANES;
        let sums = pulp::Arch::new().dispatch(ResampledSums { terms: self, draws });
        sums.chunks_exact(width)
            .map(|s| self.estimates(s))
            .collect()
    }

    /// `(S_i, S_Ti)` from the column sums of a sample of `N` rows (the parent module's formulas).
    fn estimates(&self, sums: &[f64]) -> Vec<(f64, f64)> {
        let n = self.n as f64;
        let mu = (sums[0] + sums[1]) / (2.0 * n);
        let var = sums[2] / (2.0 * n) - mu * mu;
        if self.constant || var <= 0.0 {
            return vec![(0.0, 0.0); self.k];
        }
        (0..self.k)
            .map(|i| {
                let (bd, d, dd) = (sums[3 + 3 * i], sums[4 + 3 * i], sums[5 + 3 * i]);
                ((bd - mu * d) / (n * var), dd / (2.0 * n * var))
            })
            .collect()
    }
}

/// The column sums of a table over each of a few resamples, packaged for [`pulp::Arch::dispatch`],
/// which compiles it for the CPU's SIMD level (additions only, so every level gives the same bits).
///
/// Loops: tiles of [`TILE_ROWS`] rows, then blocks, then resamples, so that a block's tile is read
/// from L1 once per resample; each (resample, block, correction) sum carries its [`WAYS`] partial
/// sums from tile to tile, so the tiling does not change the order of the additions.
struct ResampledSums<'a> {
    terms: &'a Terms,
    draws: &'a [Resample],
}

impl pulp::WithSimd for ResampledSums<'_> {
    type Output = Vec<f64>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Vec<f64> {
        let Terms { n, blocks, .. } = *self.terms;
        // [extra, missing] partial sums per (resample, block).
        let mut acc = vec![[[[0.0; LANES]; WAYS]; 2]; self.draws.len() * blocks];
        for tile in 0..n.div_ceil(TILE_ROWS) {
            for c in 0..blocks {
                let block = self.terms.block(c);
                for (s, draw) in self.draws.iter().enumerate() {
                    for (sums, rows) in acc[s * blocks + c].iter_mut().zip(draw.corrections()) {
                        let at = rows.tiles[tile] as usize..rows.tiles[tile + 1] as usize;
                        add_rows(sums, block, &rows.rows[at.clone()], at.start);
                    }
                }
            }
        }
        let full = &self.terms.full;
        acc.chunks_exact(blocks)
            .flat_map(|per_block| {
                per_block
                    .iter()
                    .enumerate()
                    .flat_map(|(c, [extra, missing])| {
                        let (extra, missing) = (fold(extra), fold(missing));
                        (0..LANES).map(move |l| (full[c * LANES + l] + extra[l]) - missing[l])
                    })
            })
            .collect()
    }
}

/// The sum of [`WAYS`] partial sums, in order.
#[inline(always)]
fn fold(ways: &[[f64; LANES]; WAYS]) -> [f64; LANES] {
    let mut sum = ways[0];
    for w in &ways[1..] {
        for l in 0..LANES {
            sum[l] += w[l];
        }
    }
    sum
}

/// Adds table rows `rows` (entries `first..` of a resample's list) into the partial sums `acc`:
/// entry `p` of the list goes to partial sum `p % WAYS`, so that consecutive additions do not wait
/// for each other.
#[inline(always)]
fn add_rows(sums: &mut [[f64; LANES]; WAYS], block: &[Line], rows: &[u32], first: usize) {
    #[inline(always)]
    fn add(acc: &mut [f64; LANES], t: &Line) {
        for l in 0..LANES {
            acc[l] += t.0[l];
        }
    }
    // A local copy, so that the partial sums live in registers.
    let mut acc = *sums;
    let head = ((WAYS - first % WAYS) % WAYS).min(rows.len());
    for (p, &r) in rows[..head].iter().enumerate() {
        add(&mut acc[(first + p) % WAYS], &block[r as usize]);
    }
    let mut groups = rows[head..].chunks_exact(WAYS);
    for g in &mut groups {
        for w in 0..WAYS {
            add(&mut acc[w], &block[g[w] as usize]);
        }
    }
    for (w, &r) in groups.remainder().iter().enumerate() {
        add(&mut acc[w], &block[r as usize]);
    }
    *sums = acc;
}

/// Rows of the design, ascending, with where each tile of [`TILE_ROWS`] rows starts among them.
#[derive(Debug, Default)]
struct Rows {
    rows: Vec<u32>,
    /// `tiles[t]` is the first entry of `rows` at or after row `t · TILE_ROWS`; last, `rows.len()`.
    tiles: Vec<u32>,
}

impl Rows {
    fn push(&mut self, row: usize, times: usize) {
        self.rows.extend(std::iter::repeat_n(row as u32, times));
    }
}

/// One bootstrap resample, as its difference from the design (every row once).
#[derive(Debug)]
struct Resample {
    /// Rows drawn `w ≥ 2` times, each `w − 1` times.
    extra: Rows,
    /// Rows not drawn.
    missing: Rows,
}

impl Resample {
    fn corrections(&self) -> [&Rows; 2] {
        [&self.extra, &self.missing]
    }
}

/// Bootstrap resample `index`: `n` draws with replacement, uniform by the widening multiply
/// `⌊u n / 2⁶⁴⌋` (bias below `n / 2⁶⁴`), counted per row.
fn resample(seed: u32, index: usize, n: usize, counts: &mut Vec<u32>) -> Resample {
    let mut rng =
        Xoshiro256PlusPlus::seed_from_u64(BOOTSTRAP_SEED ^ ((index as u64) << 32) ^ seed as u64);
    counts.clear();
    counts.resize(n, 0);
    for _ in 0..n {
        counts[((rng.next_u64() as u128 * n as u128) >> 64) as usize] += 1;
    }
    let (mut extra, mut missing) = (Rows::default(), Rows::default());
    for (r, &w) in counts.iter().enumerate() {
        if r % TILE_ROWS == 0 {
            extra.tiles.push(extra.rows.len() as u32);
            missing.tiles.push(missing.rows.len() as u32);
        }
        match w {
            0 => missing.push(r, 1),
            1 => {}
            w => extra.push(r, w as usize - 1),
        }
    }
    for rows in [&mut extra, &mut missing] {
        rows.tiles.push(rows.rows.len() as u32);
    }
    Resample { extra, missing }
}

/// Linear interpolation between order statistics at `q ∈ [0, 1]` (sorts `v`).
fn percentile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    let pos = q * (v.len() - 1) as f64;
    let (i, f) = (pos.floor() as usize, pos - pos.floor());
    if i + 1 < v.len() {
        v[i] * (1.0 - f) + v[i + 1] * f
    } else {
        v[i]
    }
}

fn interval(v: &mut [f64], confidence: f64) -> [f64; 2] {
    if v.is_empty() {
        return [f64::NAN; 2];
    }
    let lo = (1.0 - confidence) / 2.0;
    [percentile(v, lo), percentile(v, 1.0 - lo)]
}

/// Bytes of resample row lists kept for all metric groups (beyond, each group draws them again).
const DRAWS_BUDGET: usize = 64 << 20;

/// Memory bounds of [`indices_with`]: bytes of tables per metric group, bytes of row lists kept.
#[derive(Debug, Clone, Copy)]
struct Budget {
    tables: usize,
    draws: usize,
}

/// The row lists of resamples `block`.
fn draw(seed: u32, n: usize, block: Range<usize>) -> Vec<Resample> {
    block
        .into_par_iter()
        .map_init(Vec::new, |counts, r| resample(seed, r, n, counts))
        .collect()
}

/// The indices and their intervals of a validated, complete partial (see [`super::indices`]).
pub(super) fn indices(part: &Partial, bootstrap: usize, confidence: f64) -> Vec<Vec<SobolIndex>> {
    let budget = Budget {
        tables: TABLE_BUDGET,
        draws: DRAWS_BUDGET,
    };
    indices_with(part, bootstrap, confidence, budget)
}

fn indices_with(
    part: &Partial,
    bootstrap: usize,
    confidence: f64,
    budget: Budget,
) -> Vec<Vec<SobolIndex>> {
    let (m, k, n) = (part.metrics.len(), part.design.k(), part.outputs.len());
    let seed = part.design.seed;
    let table_bytes = (3 + 3 * k).div_ceil(LANES) * LANES * n * size_of::<f64>();
    let group = (budget.tables / table_bytes).max(1);
    let kept = (m > group && bootstrap.saturating_mul(n * size_of::<u32>()) <= budget.draws)
        .then(|| draw(seed, n, 0..bootstrap));
    let mut tables = Vec::new();
    let mut out = Vec::with_capacity(m);
    for first in (0..m).step_by(group) {
        Terms::group(part, first..(first + group).min(m), &mut tables);
        let points: Vec<Vec<(f64, f64)>> = tables.par_iter().map(Terms::point).collect();
        // boots[metric][parameter] = (S_i, S_Ti) of every resample, in resample order.
        let mut boots = vec![
            vec![(Vec::with_capacity(bootstrap), Vec::with_capacity(bootstrap)); k];
            tables.len()
        ];
        for start in (0..bootstrap).step_by(RESAMPLE_BLOCK) {
            let block = start..(start + RESAMPLE_BLOCK).min(bootstrap);
            let drawn;
            let draws = match &kept {
                Some(all) => &all[block],
                None => {
                    drawn = draw(seed, n, block);
                    &drawn[..]
                }
            };
            let count = draws.len();
            let tasks: Vec<(usize, Range<usize>)> = (0..tables.len())
                .flat_map(|t| {
                    (0..count)
                        .step_by(TASK_RESAMPLES)
                        .map(move |s| (t, s..(s + TASK_RESAMPLES).min(count)))
                })
                .collect();
            let results: Vec<Vec<Vec<(f64, f64)>>> = tasks
                .par_iter()
                .map(|(t, rs)| tables[*t].resampled(&draws[rs.clone()]))
                .collect();
            for ((t, _), resamples) in tasks.iter().zip(results) {
                for est in resamples {
                    for (i, (s1, st)) in est.into_iter().enumerate() {
                        boots[*t][i].0.push(s1);
                        boots[*t][i].1.push(st);
                    }
                }
            }
        }
        for (point, boots) in points.into_iter().zip(boots) {
            out.push(
                point
                    .into_iter()
                    .zip(boots)
                    .map(|((s1, st), (mut b1, mut bt))| SobolIndex {
                        first_order: s1,
                        first_order_ci: interval(&mut b1, confidence),
                        total: st,
                        total_ci: interval(&mut bt, confidence),
                    })
                    .collect(),
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sobol::SobolDesign;
    use crate::Distribution;

    /// A design of `n` rows and `k` parameters evaluated on three metrics with means far from 0.
    fn partial(n: usize, k: usize) -> Partial {
        let d = SobolDesign::new(
            (0..k).map(|i| format!("x{i}")).collect(),
            vec![
                Distribution::Uniform {
                    low: -1.0,
                    high: 2.0
                };
                k
            ],
            n,
            17,
        )
        .unwrap();
        let f = |x: &[f64]| -> Result<Vec<f64>, ()> {
            let lin: f64 = x.iter().enumerate().map(|(i, v)| v / (1 + i) as f64).sum();
            Ok(vec![
                50.0 + lin + x[0] * x[k - 1],
                -3e3 + (x[1] * 2.0).sin() * x[0].exp(),
                1.0 + x.iter().map(|v| v * v).product::<f64>(),
            ])
        };
        d.run(
            0..n,
            vec!["a".into(), "b".into(), "c".into()],
            "t".into(),
            f,
            || {},
        )
        .unwrap()
    }

    /// The naive oracle: the parent module's formulas evaluated directly, two-pass, over `rows`.
    fn naive(part: &Partial, metric: usize, rows: &[usize]) -> Vec<(f64, f64)> {
        let (m, k) = (part.metrics.len(), part.design.k());
        let y = |r: usize, p: usize| part.outputs[r][p * m + metric];
        let n = rows.len() as f64;
        let mu = rows.iter().map(|&r| y(r, 0) + y(r, 1)).sum::<f64>() / (2.0 * n);
        let var = rows
            .iter()
            .map(|&r| (y(r, 0) - mu).powi(2) + (y(r, 1) - mu).powi(2))
            .sum::<f64>()
            / (2.0 * n);
        (0..k)
            .map(|i| {
                let s1 = rows
                    .iter()
                    .map(|&r| (y(r, 1) - mu) * (y(r, 2 + i) - y(r, 0)))
                    .sum::<f64>()
                    / n
                    / var;
                let st = rows
                    .iter()
                    .map(|&r| (y(r, 0) - y(r, 2 + i)).powi(2))
                    .sum::<f64>()
                    / (2.0 * n)
                    / var;
                (s1, st)
            })
            .collect()
    }

    fn assert_close(a: &[(f64, f64)], b: &[(f64, f64)], what: &str) {
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            for (u, v) in [(x.0, y.0), (x.1, y.1)] {
                assert!((u - v).abs() <= 1e-12, "{what} parameter {i}: {u} vs {v}");
            }
        }
    }

    #[test]
    fn sums_of_tabulated_terms_match_the_direct_formulas() {
        // n not a multiple of the tile, k giving a partly padded last block.
        for (n, k) in [(700, 3), (300, 5), (64, 2)] {
            let part = partial(n, k);
            let mut tables = Vec::new();
            Terms::group(&part, 0..3, &mut tables);
            let all: Vec<usize> = (0..n).collect();
            let draws: Vec<Resample> = (0..5)
                .map(|r| resample(part.design.seed, r, n, &mut Vec::new()))
                .collect();
            for (metric, terms) in tables.iter().enumerate() {
                assert_close(&terms.point(), &naive(&part, metric, &all), "point");
                for (r, est) in terms.resampled(&draws).iter().enumerate() {
                    assert_close(est, &naive(&part, metric, &drawn(&draws[r], n)), "resample");
                }
            }
        }
    }

    /// The drawn rows of a resample, each as often as it was drawn.
    fn drawn(r: &Resample, n: usize) -> Vec<usize> {
        let mut count = vec![1; n];
        r.extra.rows.iter().for_each(|&x| count[x as usize] += 1);
        r.missing.rows.iter().for_each(|&x| count[x as usize] -= 1);
        (0..n)
            .flat_map(|x| std::iter::repeat_n(x, count[x]))
            .collect()
    }

    #[test]
    fn resamples_are_corrections_of_n_draws_with_tile_starts() {
        let r = resample(3, 7, 1000, &mut Vec::new());
        assert_eq!(drawn(&r, 1000).len(), 1000);
        // About 1/e of the rows are missing, as many extra.
        assert!(
            (300..440).contains(&r.missing.rows.len()),
            "{}",
            r.missing.rows.len()
        );
        for rows in r.corrections() {
            assert!(rows.rows.windows(2).all(|w| w[0] <= w[1]));
            assert_eq!(rows.tiles.len(), 1000usize.div_ceil(TILE_ROWS) + 1);
            for (t, &at) in rows.tiles.iter().enumerate() {
                let first_row = (t * TILE_ROWS) as u32;
                assert_eq!(at as usize, rows.rows.partition_point(|&x| x < first_row));
            }
        }
        assert!(r.missing.rows.windows(2).all(|w| w[0] < w[1]));
        // Another index, another resample; the same index, the same one.
        assert_ne!(
            drawn(&r, 1000),
            drawn(&resample(3, 8, 1000, &mut Vec::new()), 1000)
        );
        assert_eq!(
            drawn(&r, 1000),
            drawn(&resample(3, 7, 1000, &mut Vec::new()), 1000)
        );
    }

    #[test]
    fn grouping_and_keeping_the_draws_do_not_change_a_bit() {
        let part = partial(600, 4);
        let one = indices_with(
            &part,
            150,
            0.9,
            Budget {
                tables: usize::MAX,
                draws: 0,
            },
        );
        for budget in [
            Budget {
                tables: 1,
                draws: 0,
            },
            Budget {
                tables: 1,
                draws: usize::MAX,
            },
            Budget {
                tables: 2 * 600 * 8 * 16,
                draws: usize::MAX,
            },
        ] {
            assert_eq!(indices_with(&part, 150, 0.9, budget), one, "{budget:?}");
        }
    }

    #[test]
    fn a_constant_metric_has_zero_indices() {
        let mut part = partial(64, 2);
        for row in &mut part.outputs {
            for p in 0..4 {
                row[p * 3 + 2] = 7.25;
            }
        }
        let s = indices(&part, 20, 0.95);
        for x in &s[2] {
            assert_eq!((x.first_order, x.total), (0.0, 0.0));
            assert_eq!((x.first_order_ci, x.total_ci), ([0.0; 2], [0.0; 2]));
        }
    }
}
