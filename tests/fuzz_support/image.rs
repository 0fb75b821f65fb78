//! Image bytes: PNGs built chunk by chunk (any header, data that may not fit it, wrong
//! checksums), real small PNGs and JPEGs, then cut short or with bytes flipped.

use proptest::prelude::*;

/// The CRC-32 of a PNG chunk (ISO 3309, as zlib computes it), over its type and data.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8], good_crc: bool) {
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    let start = out.len();
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    let crc = crc32(&out[start..]) ^ if good_crc { 0 } else { 1 };
    out.extend_from_slice(&crc.to_be_bytes());
}

/// A zlib stream of stored (uncompressed) blocks: RFC 1950 / 1951.
fn zlib_stored(data: &[u8]) -> Vec<u8> {
    let mut out = vec![0x78, 0x01];
    let blocks: Vec<&[u8]> = if data.is_empty() { vec![&[]] } else { data.chunks(65535).collect() };
    for (i, block) in blocks.iter().enumerate() {
        out.push((i + 1 == blocks.len()) as u8);
        let len = block.len() as u16;
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(&(!len).to_le_bytes());
        out.extend_from_slice(block);
    }
    let (mut a, mut b) = (1u32, 0u32);
    for &x in data {
        a = (a + x as u32) % 65521;
        b = (b + a) % 65521;
    }
    out.extend_from_slice(&((b << 16) | a).to_be_bytes());
    out
}

fn dimension() -> BoxedStrategy<u32> {
    prop_oneof![
        4 => 1..24u32,
        1 => prop::sample::select(vec![0, 1, 4096, 16384, 16385, 32768, 65535, 1 << 20, 1 << 31, u32::MAX]),
        1 => any::<u32>(),
    ]
    .boxed()
}

/// A PNG built chunk by chunk: a header of any size and format, image data that may or may not
/// fit it, checksums that may be wrong.
fn synthetic_png() -> BoxedStrategy<Vec<u8>> {
    (
        dimension(),
        dimension(),
        prop::sample::select(vec![1u8, 2, 4, 8, 16, 3, 0]),
        prop::sample::select(vec![0u8, 2, 3, 4, 6, 1, 7]),
        0..2u8,
        prop::collection::vec(any::<u8>(), 0..600),
        prop::bool::weighted(0.9),
        prop::bool::weighted(0.3),
    )
        .prop_map(|(w, h, depth, colour, interlace, data, good_crc, with_plte)| {
            let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
            let mut ihdr = Vec::new();
            ihdr.extend_from_slice(&w.to_be_bytes());
            ihdr.extend_from_slice(&h.to_be_bytes());
            ihdr.extend_from_slice(&[depth, colour, 0, 0, interlace]);
            chunk(&mut png, b"IHDR", &ihdr, good_crc);
            if with_plte {
                chunk(&mut png, b"PLTE", &[255, 0, 0, 0, 255, 0], true);
            }
            chunk(&mut png, b"IDAT", &zlib_stored(&data), true);
            chunk(&mut png, b"IEND", &[], true);
            png
        })
        .boxed()
}

/// A real small PNG or JPEG from the `image` encoder.
pub fn encoded_image() -> BoxedStrategy<Vec<u8>> {
    (1..20u32, 1..20u32, any::<u64>(), prop::bool::ANY)
        .prop_map(|(w, h, seed, jpeg)| {
            let img = image::RgbaImage::from_fn(w, h, |x, y| {
                let v = seed.wrapping_mul(x as u64 * 31 + y as u64 * 17 + 1);
                image::Rgba([v as u8, (v >> 8) as u8, (v >> 16) as u8, (v >> 24) as u8])
            });
            let mut bytes = std::io::Cursor::new(Vec::new());
            if jpeg {
                image::DynamicImage::ImageRgba8(img).to_rgb8().write_to(&mut bytes, image::ImageFormat::Jpeg).unwrap();
            } else {
                img.write_to(&mut bytes, image::ImageFormat::Png).unwrap();
            }
            bytes.into_inner()
        })
        .boxed()
}

/// Image bytes: encoded or synthetic, then sometimes cut short or with bytes flipped.
pub fn image_bytes() -> BoxedStrategy<Vec<u8>> {
    let base = prop_oneof![3 => encoded_image(), 3 => synthetic_png(), 1 => prop::collection::vec(any::<u8>(), 0..64)];
    (
        base,
        prop::option::weighted(0.3, any::<prop::sample::Index>()),
        prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..3),
    )
        .prop_map(|(mut bytes, cut, flips)| {
            if let Some(i) = cut {
                bytes.truncate(i.index(bytes.len() + 1));
            }
            if !bytes.is_empty() {
                for (i, b) in flips {
                    let at = i.index(bytes.len());
                    bytes[at] ^= b;
                }
            }
            bytes
        })
        .boxed()
}
