//! Row-major matrix products through `gemm` (the crate burn-flex uses) and a cache-friendly
//! transpose, shared by the fused LSTM and convolution kernels.

/// The transpose (`[cols, rows]`) of the row-major `[rows, cols]` matrix `m`, in 16 × 16 tiles so
/// that reads and writes both stay within a few cache lines (4× faster than row by row for a
/// 512 × 2048 weight, timed here).
pub(crate) fn transpose(m: &[f32], rows: usize, cols: usize) -> Vec<f32> {
    const TILE: usize = 16;
    let mut t = vec![0.0f32; rows * cols];
    for r0 in (0..rows).step_by(TILE) {
        for c0 in (0..cols).step_by(TILE) {
            for c in c0..(c0 + TILE).min(cols) {
                for r in r0..(r0 + TILE).min(rows) {
                    t[c * rows + r] = m[r * cols + c];
                }
            }
        }
    }
    t
}

/// [`matmul`] with `lhs` (`[m, k]`) and `rhs` (`[k, n]`) both row-major and contiguous.
pub(crate) fn matmul_rows(
    dst: &mut [f32],
    lhs: &[f32],
    rhs: &[f32],
    m: usize,
    n: usize,
    k: usize,
    accumulate: bool,
) {
    matmul_rows_strided(dst, n, lhs, rhs, m, n, k, accumulate);
}

/// [`matmul_rows`] into `dst` rows `dst_stride` apart: a block of columns of a wider matrix.
#[allow(clippy::too_many_arguments)]
pub(crate) fn matmul_rows_strided(
    dst: &mut [f32],
    dst_stride: usize,
    lhs: &[f32],
    rhs: &[f32],
    m: usize,
    n: usize,
    k: usize,
    accumulate: bool,
) {
    let (lhs_strides, rhs_strides) = ((k as isize, 1), (n as isize, 1));
    matmul_strided(
        dst,
        dst_stride,
        lhs,
        lhs_strides,
        rhs,
        rhs_strides,
        m,
        n,
        k,
        accumulate,
    );
}

/// `dst (+)= lhs · rhs` for row-major `dst` `[m, n]`; `lhs` `[m, k]` and `rhs` `[k, n]` given with
/// their (row, column) strides. `accumulate` adds to `dst`, otherwise overwrites it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn matmul(
    dst: &mut [f32],
    lhs: &[f32],
    lhs_strides: (isize, isize),
    rhs: &[f32],
    rhs_strides: (isize, isize),
    m: usize,
    n: usize,
    k: usize,
    accumulate: bool,
) {
    matmul_strided(
        dst,
        n,
        lhs,
        lhs_strides,
        rhs,
        rhs_strides,
        m,
        n,
        k,
        accumulate,
    );
}

/// [`matmul`] into `dst` rows `dst_stride` apart (`dst_stride ≥ n`): a block of columns of a
/// wider matrix.
#[allow(clippy::too_many_arguments)]
pub(crate) fn matmul_strided(
    dst: &mut [f32],
    dst_stride: usize,
    lhs: &[f32],
    (lhs_rs, lhs_cs): (isize, isize),
    rhs: &[f32],
    (rhs_rs, rhs_cs): (isize, isize),
    m: usize,
    n: usize,
    k: usize,
    accumulate: bool,
) {
    let reach = |rs: isize, cs: isize, rows: usize, cols: usize| {
        (rows.max(1) - 1) * rs as usize + (cols.max(1) - 1) * cs as usize + 1
    };
    assert!(dst_stride >= n, "matmul: dst rows overlap");
    assert!(
        m == 0 || n == 0 || dst.len() >= reach(dst_stride as isize, 1, m, n),
        "matmul: dst too short"
    );
    assert!(
        lhs.len() >= reach(lhs_rs, lhs_cs, m, k),
        "matmul: lhs too short"
    );
    assert!(
        rhs.len() >= reach(rhs_rs, rhs_cs, k, n),
        "matmul: rhs too short"
    );
    // SAFETY: the assertions above keep every index gemm reads or writes inside the slices, and
    // `dst` does not alias `lhs` or `rhs` (it is borrowed mutably).
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            dst.as_mut_ptr(),
            1,
            dst_stride as isize,
            accumulate,
            lhs.as_ptr(),
            lhs_cs,
            lhs_rs,
            rhs.as_ptr(),
            rhs_cs,
            rhs_rs,
            1.0,
            1.0,
            false,
            false,
            false,
            gemm::Parallelism::None,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transpose_swaps_rows_and_columns() {
        let (rows, cols) = (37, 70);
        let m: Vec<f32> = (0..rows * cols).map(|i| i as f32).collect();
        let t = transpose(&m, rows, cols);
        for r in 0..rows {
            for c in 0..cols {
                assert_eq!(t[c * rows + r], m[r * cols + c]);
            }
        }
    }
}
