//! The reference clip's crop (`fixtures/vtest_f030-034_crop488x184.y4m`, frame 0) tiled to 640x480 as
//! I420: real pixels at full size for the wasm timings, without embedding the 46 MB clip.

use cobotsense_core::vision::y4m::Y4m;

/// Frame 0 of the Y4M `crop` repeated over a 640x480 I420 frame.
pub fn tiled_frame(crop: &[u8]) -> Vec<u8> {
    let clip = Y4m::parse(crop).expect("the fixture crop is a Y4M clip");
    let [y, u, v] = clip.frames()[0].planes();
    let (cw, ch) = (clip.width(), clip.height());
    let (width, height) = (640, 480);
    let mut i420 = vec![0u8; width * height * 3 / 2];
    let (luma, chroma) = i420.split_at_mut(width * height);
    let (tu, tv) = chroma.split_at_mut(width * height / 4);
    for (i, l) in luma.iter_mut().enumerate() {
        *l = y[(i / width) % ch * cw + (i % width) % cw];
    }
    for i in 0..width * height / 4 {
        let (x, row) = (i % (width / 2), i / (width / 2));
        let source = row % (ch / 2) * (cw / 2) + x % (cw / 2);
        (tu[i], tv[i]) = (u[source], v[source]);
    }
    i420
}
