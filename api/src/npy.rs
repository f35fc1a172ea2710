//! NumPy `.npy` arrays (version 1.0, C order): frames and labels of datasets (`u8`, `u16`) and
//! cached features (`f16`), read in Python with `numpy.load(path, mmap_mode="r")`.

use crate::error::ApiError;

/// The element types Hearth writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NpyDtype {
    U8,
    U16,
    F16,
    F32,
}

impl NpyDtype {
    /// NumPy's `descr` string.
    pub fn descr(self) -> &'static str {
        match self {
            NpyDtype::U8 => "|u1",
            NpyDtype::U16 => "<u2",
            NpyDtype::F16 => "<f2",
            NpyDtype::F32 => "<f4",
        }
    }

    /// Bytes per element.
    pub fn size(self) -> usize {
        match self {
            NpyDtype::U8 => 1,
            NpyDtype::U16 | NpyDtype::F16 => 2,
            NpyDtype::F32 => 4,
        }
    }
}

/// A decoded array: its type, shape and little-endian element bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct NpyArray {
    pub dtype: NpyDtype,
    pub shape: Vec<usize>,
    pub bytes: Vec<u8>,
}

/// Encodes a C-ordered `u8` array of `shape` as `.npy` version 1.0.
pub fn write_npy_u8(shape: &[usize], data: &[u8]) -> Vec<u8> {
    assert_eq!(
        shape.iter().product::<usize>(),
        data.len(),
        "shape does not match the data"
    );
    npy_with_header(NpyDtype::U8, shape, data)
}

/// Encodes a C-ordered `u16` array of `shape` as `.npy` version 1.0 (little-endian, `<u2`).
pub fn write_npy_u16(shape: &[usize], data: &[u16]) -> Vec<u8> {
    assert_eq!(
        shape.iter().product::<usize>(),
        data.len(),
        "shape does not match the data"
    );
    let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
    npy_with_header(NpyDtype::U16, shape, &bytes)
}

/// Encodes a C-ordered array of `shape` as half floats (`<f2`), rounding each value to the
/// nearest `f16`.
pub fn write_npy_f16(shape: &[usize], data: &[f32]) -> Vec<u8> {
    assert_eq!(
        shape.iter().product::<usize>(),
        data.len(),
        "shape does not match the data"
    );
    let bytes: Vec<u8> = data
        .iter()
        .flat_map(|&v| half::f16::from_f32(v).to_le_bytes())
        .collect();
    npy_with_header(NpyDtype::F16, shape, &bytes)
}

/// The `.npy` 1.0 file of `bytes` with `dtype` and `shape`.
/// Encodes a C-ordered `f32` array of `shape` as `.npy` version 1.0 (little-endian, `<f4`).
pub fn write_npy_f32(shape: &[usize], data: &[f32]) -> Vec<u8> {
    assert_eq!(
        shape.iter().product::<usize>(),
        data.len(),
        "shape does not match the data"
    );
    let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
    npy_with_header(NpyDtype::F32, shape, &bytes)
}

fn npy_with_header(dtype: NpyDtype, shape: &[usize], bytes: &[u8]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let tuple = if dims.len() == 1 {
        format!("({},)", dims[0])
    } else {
        format!("({})", dims.join(", "))
    };
    let descr = dtype.descr();
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {tuple}, }}");
    // Magic (6) + version (2) + length (2) + header + '\n', padded to a multiple of 64.
    let total = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - total % 64) % 64));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + bytes.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(bytes);
    out
}

/// Decodes a C-ordered `.npy` 1.0 array of one of [`NpyDtype`]'s types; `origin` (a path)
/// names it in errors.
pub fn read_npy(bytes: &[u8], origin: &str) -> Result<NpyArray, ApiError> {
    let bad = |m: &str| ApiError::Dataset {
        path: origin.to_string(),
        message: m.to_string(),
    };
    if bytes.len() < 10 || &bytes[..8] != b"\x93NUMPY\x01\x00" {
        return Err(bad("not a version 1.0 .npy file"));
    }
    let n = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(
        bytes
            .get(10..10 + n)
            .ok_or_else(|| bad("truncated header"))?,
    )
    .map_err(|_| bad("header is not text"))?;
    if header.contains("'fortran_order': True") {
        return Err(bad("only C-ordered arrays are supported"));
    }
    let dtype = [NpyDtype::U8, NpyDtype::U16, NpyDtype::F16, NpyDtype::F32]
        .into_iter()
        .find(|d| header.contains(&format!("'{}'", d.descr())))
        .ok_or_else(|| bad("only u8, little-endian u16 and f16 arrays are supported"))?;
    let inside = header
        .split("'shape': (")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .ok_or_else(|| bad("no shape"))?;
    let shape: Vec<usize> = inside
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().map_err(|_| bad("bad shape")))
        .collect::<Result<_, _>>()?;
    let data = &bytes[10 + n..];
    if shape.iter().product::<usize>() * dtype.size() != data.len() {
        return Err(bad(
            "data length does not match the shape (truncated file?)",
        ));
    }
    Ok(NpyArray {
        dtype,
        shape,
        bytes: data.to_vec(),
    })
}

/// Decodes a `u8` array: (shape, data).
pub fn read_npy_u8(bytes: &[u8], origin: &str) -> Result<(Vec<usize>, Vec<u8>), ApiError> {
    let a = read_npy(bytes, origin)?;
    expect(&a, NpyDtype::U8, origin)?;
    Ok((a.shape, a.bytes))
}

/// Decodes a `u16` array: (shape, data).
pub fn read_npy_u16(bytes: &[u8], origin: &str) -> Result<(Vec<usize>, Vec<u16>), ApiError> {
    let a = read_npy(bytes, origin)?;
    expect(&a, NpyDtype::U16, origin)?;
    let data = a
        .bytes
        .chunks_exact(2)
        .map(|b| u16::from_le_bytes([b[0], b[1]]))
        .collect();
    Ok((a.shape, data))
}

/// Decodes an `f16` array, widened to `f32`: (shape, data).
pub fn read_npy_f16(bytes: &[u8], origin: &str) -> Result<(Vec<usize>, Vec<f32>), ApiError> {
    let a = read_npy(bytes, origin)?;
    expect(&a, NpyDtype::F16, origin)?;
    let data = a
        .bytes
        .chunks_exact(2)
        .map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32())
        .collect();
    Ok((a.shape, data))
}

fn expect(a: &NpyArray, dtype: NpyDtype, origin: &str) -> Result<(), ApiError> {
    if a.dtype == dtype {
        return Ok(());
    }
    Err(ApiError::Dataset {
        path: origin.to_string(),
        message: format!(
            "expected a {} array, found {}",
            dtype.descr(),
            a.dtype.descr()
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrays_round_trip_and_headers_align_to_64_bytes() {
        let data: Vec<u8> = (0..2 * 3 * 4).map(|i| i as u8).collect();
        let bytes = write_npy_u8(&[2, 3, 4], &data);
        let n = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + n) % 64, 0);
        assert_eq!(read_npy_u8(&bytes, "t").unwrap(), (vec![2, 3, 4], data));
        assert!(read_npy_u8(&bytes[..bytes.len() - 1], "t").is_err());
        let wide: Vec<u16> = vec![0, 1, 65535];
        let bytes = write_npy_u16(&[3], &wide);
        assert_eq!(read_npy_u16(&bytes, "t").unwrap(), (vec![3], wide));
    }

    #[test]
    fn half_floats_round_trip_within_f16_precision() {
        let data = vec![0.0f32, 1.0, -2.5, 0.3333, 1000.0];
        let bytes = write_npy_f16(&[5, 1], &data);
        let (shape, back) = read_npy_f16(&bytes, "f.npy").unwrap();
        assert_eq!(shape, vec![5, 1]);
        for (a, b) in data.iter().zip(&back) {
            assert!((a - b).abs() <= a.abs() * 1e-3, "{a} -> {b}");
        }
        let err = read_npy_u8(&bytes, "f.npy").unwrap_err().to_string();
        assert!(err.contains("f.npy") && err.contains("<f2"), "{err}");
    }
}
