//! The coarse levels: the aggregation of a level's unknowns by cells, the Galerkin product
//! `Pᵀ A P` onto the aggregates, and the compressed rows that hold the levels' matrices.

use super::super::operator::sparse_dot;
use crate::rows::{counting_sort, RowChunks};
use faer::sparse::SparseRowMatRef;

/// A compressed-row matrix owned by a coarse level, its values in single precision (see
/// [`Multigrid`](super::Multigrid): products read 8 instead of 12 bytes per nonzero).
#[derive(Clone, Debug, Default)]
pub(super) struct Csr {
    pub(super) row_ptr: Vec<u32>,
    pub(super) col_idx: Vec<u32>,
    pub(super) values: Vec<f32>,
}

impl Csr {
    pub(super) fn rows(&self) -> Rows<'_> {
        Rows {
            row_ptr: &self.row_ptr,
            col_idx: &self.col_idx,
            values: &self.values,
        }
    }
}

/// The rows of a level's matrix: on the finest level the pressure system's structure with
/// [`Multigrid`](super::Multigrid)'s single-precision copy of its values, below it the level's own [`Csr`].
#[derive(Clone, Copy, Debug)]
pub(super) struct Rows<'a> {
    pub(super) row_ptr: &'a [u32],
    pub(super) col_idx: &'a [u32],
    pub(super) values: &'a [f32],
}

impl<'a> Rows<'a> {
    /// `matrix`'s structure with `values` (its values rounded to f32).
    pub(super) fn of(matrix: SparseRowMatRef<'a, u32, f64>, values: &'a [f32]) -> Self {
        Rows {
            row_ptr: matrix.symbolic().row_ptr(),
            col_idx: matrix.symbolic().col_idx(),
            values,
        }
    }

    pub(super) fn nrows(&self) -> usize {
        self.row_ptr.len().saturating_sub(1)
    }

    /// Row `i` times `x`.
    pub(super) fn dot(&self, i: usize, x: &[f64]) -> f64 {
        let range = self.row_ptr[i] as usize..self.row_ptr[i + 1] as usize;
        sparse_dot(&self.col_idx[range.clone()], &self.values[range], x)
    }

    pub(super) fn row(&self, i: usize) -> impl Iterator<Item = (usize, f64)> + 'a {
        let range = self.row_ptr[i] as usize..self.row_ptr[i + 1] as usize;
        self.col_idx[range.clone()]
            .iter()
            .zip(&self.values[range])
            .map(|(&j, &v)| (j as usize, f64::from(v)))
    }
}

/// The grouping of a level's unknowns into the next level's (empty on the coarsest level).
#[derive(Clone, Debug, Default)]
pub(super) struct Aggregation {
    /// Coarse index of each unknown of this level.
    pub(super) aggregate: Vec<u32>,
    /// Members of each coarse unknown, compressed (`member_ptr`, `members`), ascending.
    pub(super) member_ptr: Vec<u32>,
    pub(super) members: Vec<u32>,
}

thread_local! {
    /// The sparse accumulator of [`galerkin`], one per thread: the entry index of each
    /// coarse column in the row being summed, `u32::MAX` when absent (kept across builds, so its
    /// memory is the largest coarse level per thread).
    static SLOTS: std::cell::RefCell<Vec<u32>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// `out = Pᵀ A P` for the aggregation `level` onto `coarse` unknowns, `fine` being `A`. Each coarse row sums its
/// members' rows into a sparse accumulator; its entries stay in order of first appearance
/// (unsorted: the products do not need sorted columns), so every sum is taken in the same order
/// for any thread count.
pub(super) fn galerkin(
    chunks: &mut RowChunks<(u32, f64)>,
    level: &Aggregation,
    fine: Rows<'_>,
    coarse: usize,
    out: &mut Csr,
) {
    chunks.build(coarse, |row, entries| {
        SLOTS.with_borrow_mut(|slots| {
            // Every slot is empty between rows; only the length may differ from the last use.
            if slots.len() < coarse {
                slots.resize(coarse, u32::MAX);
            }
            let start = entries.len();
            let members =
                &level.members[level.member_ptr[row] as usize..level.member_ptr[row + 1] as usize];
            for &i in members {
                for (j, v) in fine.row(i as usize) {
                    let c = level.aggregate[j];
                    match slots[c as usize] {
                        u32::MAX => {
                            slots[c as usize] = entries.len() as u32;
                            entries.push((c, v));
                        }
                        k => entries[k as usize].1 += v,
                    }
                }
            }
            // Leave every slot empty again for the next row.
            for &(c, _) in &entries[start..] {
                slots[c as usize] = u32::MAX;
            }
        });
    });
    out.col_idx.clear();
    out.values.clear();
    let (col_idx, values) = (&mut out.col_idx, &mut out.values);
    chunks.concat(&mut out.row_ptr, |chunk| {
        col_idx.extend(chunk.iter().map(|e| e.0));
        values.extend(chunk.iter().map(|e| e.1 as f32));
    });
}

/// The most boxes of [`aggregate`]'s counting sort per unknown.
const MAX_BOXES_PER_UNKNOWN: usize = 64;

/// Groups the unknowns of cell keys `cell` by key (aggregates numbered in ascending key order,
/// members ascending) into `out`, writes each aggregate's key to `keys` and returns the number of
/// aggregates. A counting sort over the boxes of the keys' bounding box (at most a few times the
/// number of unknowns: a level's cells hold about 2^D unknowns each, and the unknowns fill a good
/// part of their bounding box); every occupied box is an aggregate. `boxes` are reused buffers.
pub(super) fn aggregate(
    cell: &[[i64; 3]],
    out: &mut Aggregation,
    boxes: &mut (Vec<usize>, Vec<u32>),
    keys: &mut Vec<[i64; 3]>,
) -> usize {
    let n = cell.len();
    out.member_ptr.clear();
    keys.clear();
    if n == 0 {
        out.aggregate.clear();
        out.members.clear();
        out.member_ptr.push(0);
        return 0;
    }
    let (mut lo, mut hi) = ([i64::MAX; 3], [i64::MIN; 3]);
    for key in cell {
        for d in 0..3 {
            lo[d] = lo[d].min(key[d]);
            hi[d] = hi[d].max(key[d]);
        }
    }
    // The boxes of the bounding box, counted without overflow: keys far apart (a blown-up state,
    // before the runaway guard stops the run) would need more boxes than memory holds, and are
    // grouped by sorting instead (the same aggregates in the same order).
    let boxes_needed: f64 = (0..3)
        .map(|d| (i128::from(hi[d]) - i128::from(lo[d]) + 1) as f64)
        .product();
    if boxes_needed > (MAX_BOXES_PER_UNKNOWN * n) as f64 {
        let members = &mut out.members;
        members.clear();
        members.extend(0..n as u32);
        members.sort_by_key(|&i| cell[i as usize]);
        for (k, &i) in members.iter().enumerate() {
            if k == 0 || cell[members[k - 1] as usize] != cell[i as usize] {
                out.member_ptr.push(k as u32);
                keys.push(cell[i as usize]);
            }
        }
    } else {
        let extent: [usize; 3] = std::array::from_fn(|d| (hi[d] - lo[d]) as usize + 1);
        // Row-major with the first axis most significant: ascending box is ascending key.
        let linear = |key: &[i64; 3]| {
            ((key[0] - lo[0]) as usize * extent[1] + (key[1] - lo[1]) as usize) * extent[2]
                + (key[2] - lo[2]) as usize
        };
        let (box_of, box_start) = boxes;
        box_of.clear();
        box_of.extend(cell.iter().map(linear));
        counting_sort(box_of, extent.iter().product(), box_start, &mut out.members);
        // Every occupied box is an aggregate.
        for first in box_start.windows(2).filter(|w| w[1] > w[0]).map(|w| w[0]) {
            out.member_ptr.push(first);
            keys.push(cell[out.members[first as usize] as usize]);
        }
    }
    out.member_ptr.push(n as u32);
    out.aggregate.clear();
    out.aggregate.resize(n, 0);
    for (a, range) in out.member_ptr.windows(2).enumerate() {
        for &i in &out.members[range[0] as usize..range[1] as usize] {
            out.aggregate[i as usize] = a as u32;
        }
    }
    keys.len()
}
