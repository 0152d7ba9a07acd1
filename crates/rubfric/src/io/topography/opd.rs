//! Wyko / Bruker Vision OPD (e.g. `opd-1.opd`).
//!
//! Layout, as documented by Gwyddion's `modules/file/opdfile.c` (D. Nečas) and
//! SurfaceTopography's `IO/OPD.py`; written here from that description:
//!
//! * bytes 0–1: `01 00`; then a directory of 24-byte block descriptors, the first of
//!   which describes the directory itself (`Directory`, type 1, length = 24 × number of
//!   blocks, flags `0xFFFF`).
//! * descriptor: name (16 bytes, NUL padded), type (u16: 3 array, 5 text, 6 short,
//!   7 float, 8 double, 12 long), length (u32), flags (u16), little endian.
//! * block contents follow the directory back to back, in descriptor order.
//! * an array block starts with `nx`, `ny`, element size (u16 each; 4 float, 2 int16,
//!   1 byte), then the values **column by column**: for each `x` the `ny` values of
//!   that column from the top row down, which is why the reader flips the rows
//!   (Gwyddion and SurfaceTopography do the same).
//!
//! Height channels are the arrays named `Raw`, `RAW_DATA`, `RAW DATA`, `OPD` or
//! `SAMPLE_DATA` (intensity arrays such as `Image` are not heights). Calibration: the
//! float blocks `Pixel_size` (mm), `Aspect` (y/x pixel ratio, default 1), `Wavelength`
//! (nm) and the optional `Mult` (default 1, any numeric type): height = value ×
//! Wavelength / Mult, size = (nx × Pixel_size, ny × Pixel_size × Aspect).
//!
//! **Undefined points**: float values ≥ 1e38 (+∞ included) and NaN, int16 values ≥ 32766
//! (Gwyddion's `OPD_BAD_FLOAT`, `OPD_BAD_INT16`). Gwyddion reads int16 data as unsigned
//! and SurfaceTopography as signed; this reader reads them as signed, so negative heights
//! stay valid (the difference matters only for int16 files, none of which is in the test
//! data). A value of -∞, a pixel size outside [`super::limits`]' range or a height scale
//! giving heights above [`super::limits::HEIGHT_MAX`] is an error naming the block.

use super::binary::{grid_points, latin1_field, positive, Bin};
use super::settings::{info, Settings};
use super::{limits, Format, ReadErrorKind};
use crate::surface::topography::Topography;

pub(crate) const MAGIC: &[u8] = b"\x01\x00Directory";
const BLOCK: usize = 24;
const HEIGHT_NAMES: [&str; 5] = ["Raw", "RAW_DATA", "RAW DATA", "OPD", "SAMPLE_DATA"];

#[derive(Debug, Clone)]
struct Block {
    name: String,
    kind: u16,
    offset: usize,
    len: usize,
}

fn blocks(bin: &Bin<'_>) -> Result<Vec<Block>, ReadErrorKind> {
    let dir_name = latin1_field(bin.bytes(2, 16, "the directory block")?);
    let dir_kind = bin.u16_le(18, "the directory type")?;
    let dir_len = bin.u32_le(20, "the directory length")? as usize;
    if dir_name != "Directory" || dir_kind != 1 {
        return Err(bin.corrupt(format!(
            "the first block is '{dir_name}' of type {dir_kind}, not the directory"
        )));
    }
    if dir_len < BLOCK || !dir_len.is_multiple_of(BLOCK) {
        return Err(bin.corrupt(format!(
            "the directory length {dir_len} is not a multiple of {BLOCK}"
        )));
    }
    bin.bytes(2, dir_len, "the directory")?;
    let count = dir_len / BLOCK;
    let mut offset = 2 + dir_len;
    let mut out = Vec::with_capacity(count);
    for i in 1..count {
        let at = 2 + i * BLOCK;
        let name = latin1_field(bin.bytes(at, 16, "a block descriptor")?);
        let kind = bin.u16_le(at + 16, "a block type")?;
        let len = bin.u32_le(at + 18, "a block length")? as usize;
        if len > 0 {
            if offset
                .checked_add(len)
                .is_none_or(|end| end > bin.data.len())
            {
                return Err(ReadErrorKind::Truncated {
                    format: Format::Opd,
                    what: format!("block '{name}'"),
                    needed: (offset as u64).saturating_add(len as u64),
                    available: bin.data.len() as u64,
                });
            }
            out.push(Block {
                name,
                kind,
                offset,
                len,
            });
        }
        offset += len;
    }
    Ok(out)
}

fn number(bin: &Bin<'_>, block: &Block) -> Result<f64, ReadErrorKind> {
    let what = format!("block '{}'", block.name);
    let value = match (block.kind, block.len) {
        (7, 4..) => f64::from(bin.f32_le(block.offset, &what)?),
        (8, 8..) => f64::from_le_bytes(
            bin.bytes(block.offset, 8, &what)?
                .try_into()
                .map_err(|_| bin.corrupt(&what))?,
        ),
        (6, 2..) => f64::from(bin.i16_le(block.offset, &what)?),
        (12, 4..) => f64::from(bin.i32_le(block.offset, &what)?),
        _ => {
            return Err(bin.corrupt(format!(
                "{what} of type {} and length {} is not a number",
                block.kind, block.len
            )))
        }
    };
    Ok(value)
}

/// Reads an OPD file (see the module documentation).
pub(crate) fn read(bytes: &[u8], settings: &Settings) -> Result<Topography, ReadErrorKind> {
    let bin = Bin::new(bytes, Format::Opd);
    if bin.bytes(0, MAGIC.len(), "the signature")? != MAGIC {
        return Err(bin.corrupt("the file does not start with the OPD directory"));
    }
    let blocks = blocks(&bin)?;
    let find = |name: &str| blocks.iter().find(|b| b.name == name);
    let required = |name: &str| -> Result<f64, ReadErrorKind> {
        let block = find(name).ok_or_else(|| bin.corrupt(format!("no '{name}' block")))?;
        number(&bin, block)
    };
    let pixel_mm = required("Pixel_size")?;
    let pixel = limits::pixel_size(
        &format!("block 'Pixel_size' = {pixel_mm} mm"),
        pixel_mm * 1e-3,
    )
    .map_err(|m| bin.corrupt(m))?;
    let wavelength = positive(&bin, required("Wavelength")?, "Wavelength")? * 1e-9;
    let aspect = match find("Aspect") {
        Some(b) => positive(&bin, number(&bin, b)?, "Aspect")?,
        None => 1.0,
    };
    let mult = match find("Mult") {
        Some(b) => positive(&bin, number(&bin, b)?, "Mult")?,
        None => 1.0,
    };
    settings.file_declares_pixel("the OPD Pixel_size block")?;
    settings.file_declares_lateral("the OPD Pixel_size block")?;
    settings.file_declares_heights("the OPD Wavelength block")?;

    let channels: Vec<&Block> = blocks
        .iter()
        .filter(|b| b.kind == 3 && HEIGHT_NAMES.contains(&b.name.as_str()))
        .collect();
    let names = || {
        channels
            .iter()
            .enumerate()
            .map(|(i, b)| format!("{i} ({})", b.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if channels.is_empty() {
        return Err(bin.corrupt("no height array (Raw, RAW_DATA, OPD, SAMPLE_DATA)"));
    }
    let block = match &settings.channel {
        None => channels[0],
        Some(c) => {
            let c = c.trim();
            let by_index = c
                .parse::<usize>()
                .ok()
                .and_then(|i| channels.get(i).copied());
            by_index
                .or_else(|| {
                    channels
                        .iter()
                        .copied()
                        .find(|b| b.name.eq_ignore_ascii_case(c))
                })
                .ok_or_else(|| ReadErrorKind::NoSuchChannel {
                    requested: c.to_string(),
                    available: names(),
                })?
        }
    };
    let what = format!("array '{}'", block.name);
    let nx = bin.u16_le(block.offset, &what)?;
    let ny = bin.u16_le(block.offset + 2, &what)?;
    let size = bin.u16_le(block.offset + 4, &what)? as usize;
    let (nx, ny, n) = grid_points(&bin, nx.into(), ny.into())?;
    if !matches!(size, 1 | 2 | 4) {
        return Err(bin.unsupported(format!(
            "{what} has elements of {size} bytes (1, 2 and 4 are implemented)"
        )));
    }
    let data = bin.block(block.offset + 6, n, size, &what)?;
    if 6 + n * size > block.len {
        return Err(bin.corrupt(format!(
            "{what} of {nx} x {ny} points does not fit its block of {} bytes",
            block.len
        )));
    }
    let scale = wavelength / mult;
    let mut heights = vec![f64::NAN; n];
    for (k, c) in data.chunks_exact(size).enumerate() {
        let (ix, k_in_column) = (k / ny, k % ny);
        let iy = ny - 1 - k_in_column;
        let value = match size {
            4 => {
                let v = f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
                // The marker is a value >= 1e38 (+inf included); -inf is refused below.
                if v.is_nan() || v >= 1e38 {
                    f64::NAN
                } else {
                    f64::from(v) * scale
                }
            }
            2 => {
                let v = i16::from_le_bytes([c[0], c[1]]);
                if v < 32766 {
                    f64::from(v) * scale
                } else {
                    f64::NAN
                }
            }
            _ => f64::from(c[0]) * scale,
        };
        heights[iy * nx + ix] = value;
    }
    let mut notes = Vec::new();
    for name in ["Date", "Time", "Title"] {
        if let Some(b) = find(name).filter(|b| b.kind == 5) {
            if let Ok(raw) = bin.bytes(b.offset, b.len, name) {
                notes.push((name.to_lowercase(), latin1_field(raw)));
            }
        }
    }
    limits::scaled_heights(
        &format!(
            "block 'Wavelength' = {} nm over block 'Mult' = {mult}",
            wavelength * 1e9
        ),
        &heights,
    )
    .map_err(|m| bin.corrupt(m))?;
    let dy = limits::pixel_size(
        &format!(
            "the y pixel size, block 'Pixel_size' = {pixel_mm} mm times block 'Aspect' = {aspect}"
        ),
        pixel * aspect,
    )
    .map_err(|m| bin.corrupt(m))?;
    let t = Topography::new_map(nx, ny, pixel, dy, heights)?;
    Ok(t.with_info(info(Format::Opd, Some(block.name.clone()), notes)))
}
