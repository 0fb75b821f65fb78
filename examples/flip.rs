//! Mean FLIP between two PNGs (the tests' measure, tests/common): `cargo run --example flip --
//! REFERENCE.png TEST.png [MAP.png]`. For measuring a renderer against a reference by hand.

fn rgb8(img: &image::RgbaImage) -> nv_flip::FlipImageRgb8 {
    let rgb: Vec<u8> = img.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
    nv_flip::FlipImageRgb8::with_data(img.width(), img.height(), &rgb)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 {
        eprintln!("usage: flip REFERENCE.png TEST.png [MAP.png]");
        std::process::exit(1);
    }
    let open = |p: &str| image::open(p).unwrap_or_else(|e| panic!("{p}: {e}")).to_rgba8();
    let (reference, test) = (open(&args[0]), open(&args[1]));
    assert_eq!(reference.dimensions(), test.dimensions(), "the images differ in size");
    let error = nv_flip::flip(rgb8(&reference), rgb8(&test), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    println!("{:.5}", nv_flip::FlipPool::from_image(&error).mean());
    if let Some(map) = args.get(2) {
        let rgb = error.apply_color_lut(&nv_flip::magma_lut());
        image::RgbImage::from_raw(rgb.width(), rgb.height(), rgb.to_vec()).unwrap().save(map).unwrap();
    }
}
