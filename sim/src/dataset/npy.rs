//! NumPy `.npy` arrays of bytes: frames for training, read with `numpy.load(..., mmap_mode="r")`.

use crate::error::SimError;

/// Encodes a C-ordered `u8` array of `shape` as `.npy` version 1.0.
pub fn write_npy_u8(shape: &[usize], data: &[u8]) -> Vec<u8> {
    assert_eq!(
        shape.iter().product::<usize>(),
        data.len(),
        "shape does not match the data"
    );
    npy_with_header("|u1", shape, data)
}

/// Encodes a C-ordered `u16` array of `shape` as `.npy` version 1.0 (little-endian, `<u2`).
pub fn write_npy_u16(shape: &[usize], data: &[u16]) -> Vec<u8> {
    assert_eq!(
        shape.iter().product::<usize>(),
        data.len(),
        "shape does not match the data"
    );
    let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
    npy_with_header("<u2", shape, &bytes)
}

/// The `.npy` 1.0 file of `bytes` with dtype `descr` and `shape`.
fn npy_with_header(descr: &str, shape: &[usize], bytes: &[u8]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let tuple = if dims.len() == 1 {
        format!("({},)", dims[0])
    } else {
        format!("({})", dims.join(", "))
    };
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

/// Decodes a `.npy` file written by [`write_npy_u8`]: (shape, data).
pub fn read_npy_u8(bytes: &[u8], origin: &str) -> Result<(Vec<usize>, Vec<u8>), SimError> {
    let bad = |m: &str| SimError::Dataset {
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
    if !header.contains("'|u1'") || header.contains("'fortran_order': True") {
        return Err(bad("only C-ordered u8 arrays are supported"));
    }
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
    if shape.iter().product::<usize>() != data.len() {
        return Err(bad(
            "data length does not match the shape (truncated file?)",
        ));
    }
    Ok((shape, data.to_vec()))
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
    }
}
