//! MTL files: the materials an OBJ names, read into tobj's material record (the Phong numbers)
//! with the texture maps and their options beside it. Every refusal names the MTL file and its
//! line; what the renderer cannot apply is said in a warning, once per file and kind.

use std::collections::HashSet;

use crate::assets::Source;
use crate::error::UserError;
use crate::limits::FileKind;

use super::wavefront::{self, At, Lines};

/// A texture map statement (`map_Kd`, `bump`, …) with the options the renderer applies.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureMap {
    /// Relative to the scene's source.
    pub path: String,
    /// `-s u v` and `-o u v`: the map is sampled at (u, v)·s + o.
    pub scale: [f32; 2],
    pub offset: [f32; 2],
    /// `-clamp on`: no tiling outside [0, 1].
    pub clamp: bool,
    /// `-bm`: the bump map's heights are multiplied by it.
    pub bump_multiplier: f32,
}

impl TextureMap {
    /// Whether `-s` or `-o` move the texture coordinates.
    pub fn moves_uvs(&self) -> bool {
        self.scale != [1.0, 1.0] || self.offset != [0.0, 0.0]
    }
}

/// One `newmtl` block.
#[derive(Clone, Debug)]
pub struct MtlMaterial {
    /// As written (it may be empty, or hold bytes that are not UTF-8): `usemtl` names are
    /// compared with it byte for byte.
    pub name: Vec<u8>,
    /// Ka, Kd, Ks, Ke, Ns, Ni, d and illum in tobj's record (its `name` is `name` shown).
    pub phong: tobj::Material,
    pub diffuse_map: Option<TextureMap>,
    pub bump_map: Option<TextureMap>,
    /// `norm` (the PBR extension's tangent-space normal map).
    pub normal_map: Option<TextureMap>,
    /// `file:line` of its `newmtl`, for messages.
    pub origin: String,
}

/// How many words each map option takes: numbers (at least, at most) or one word.
enum Takes {
    Numbers(usize, usize),
    Word,
}

fn option(word: &[u8]) -> Option<Takes> {
    Some(match word {
        b"-s" | b"-o" | b"-t" => Takes::Numbers(1, 3),
        b"-bm" | b"-boost" | b"-texres" => Takes::Numbers(1, 1),
        b"-mm" => Takes::Numbers(1, 2),
        b"-clamp" | b"-blendu" | b"-blendv" | b"-cc" | b"-imfchan" | b"-type" => Takes::Word,
        _ => return None,
    })
}

/// What a file's warnings have said already (each option or keyword once per file).
struct Said<'a> {
    warnings: &'a mut Vec<String>,
    seen: HashSet<String>,
}

impl Said<'_> {
    fn once(&mut self, kind: String, at: At, msg: String) {
        if self.seen.insert(kind) {
            self.warnings.push(at.say(msg));
        }
    }
}

/// Parses a map statement's options and file (`rest`, after the keyword `key`).
fn map(
    at: At,
    key: &str,
    rest: &[u8],
    mtl_rel: &str,
    source: &Source,
    said: &mut Said,
) -> Result<TextureMap, UserError> {
    let mut m =
        TextureMap { path: String::new(), scale: [1.0; 2], offset: [0.0; 2], clamp: false, bump_multiplier: 1.0 };
    let mut pos = 0;
    let next_word = |pos: &mut usize| -> Option<(usize, &[u8])> {
        let start = *pos + rest[*pos..].iter().position(|b| !b.is_ascii_whitespace())?;
        let end = rest[start..].iter().position(|b| b.is_ascii_whitespace()).map_or(rest.len(), |e| start + e);
        *pos = end;
        Some((start, &rest[start..end]))
    };
    let file = loop {
        let before = pos;
        let Some((start, word)) = next_word(&mut pos) else {
            return Err(at.error(format!("{key} names no file")));
        };
        let Some(takes) = option(word) else {
            // A word that is no option (a path may start with `-`): the file, to the line's end.
            break wavefront::trim(&rest[start..]);
        };
        let name = wavefront::show(word).into_owned();
        let mut numbers = Vec::new();
        let mut value = None;
        match takes {
            Takes::Numbers(least, most) => {
                while numbers.len() < most {
                    let mut look = pos;
                    match next_word(&mut look).map(|(_, w)| wavefront::number(w)) {
                        Some(Ok(x)) => {
                            numbers.push(x);
                            pos = look;
                        }
                        _ => break,
                    }
                }
                if numbers.len() < least {
                    return Err(at.error(format!("{key} {name} needs a number")));
                }
                if numbers.iter().any(|x| !x.is_finite()) {
                    return Err(at.error(format!("{key} {name} must be finite")));
                }
            }
            Takes::Word => match next_word(&mut pos) {
                Some((_, w)) => value = Some(w),
                None => return Err(at.error(format!("{key} {name} needs a value"))),
            },
        }
        let on = |v: Option<&[u8]>| match v {
            Some(b"on") => Ok(true),
            Some(b"off") => Ok(false),
            _ => Err(at.error(format!("{key} {name} takes on or off"))),
        };
        let get = |i: usize, default: f32| numbers.get(i).copied().unwrap_or(default);
        match word {
            b"-s" => m.scale = [get(0, 1.0), get(1, 1.0)],
            b"-o" => m.offset = [get(0, 0.0), get(1, 0.0)],
            b"-clamp" => m.clamp = on(value)?,
            b"-bm" if key != "map_Kd" => m.bump_multiplier = numbers[0],
            _ => {
                // Blending, colour correction and the rest: not what this renderer draws with.
                if matches!(word, b"-blendu" | b"-blendv" | b"-cc") {
                    on(value)?;
                }
                let said_what = wavefront::show(&rest[before..pos]).trim().to_string();
                said.once(
                    format!("{key} {name}"),
                    at,
                    format!("{key} option `{said_what}` is not supported and is ignored (said once per file)"),
                );
            }
        }
    };
    m.path = wavefront::beside(mtl_rel, file);
    // Files from other machines name absolute paths there (`C:\Users\...\tex.jpg`): the file
    // of that name beside the MTL, where the textures usually travel with it.
    if !source.exists(&m.path) {
        let base = wavefront::show(file).replace('\\', "/");
        if let Some(name) = base.rsplit('/').next().filter(|n| !n.is_empty() && *n != base) {
            let near = wavefront::beside(mtl_rel, name.as_bytes());
            if source.exists(&near) {
                said.warnings.push(at.say(format!("{key}: {base} is not there; using {near}")));
                m.path = near;
            }
        }
    }
    Ok(m)
}

/// A colour statement: `r [g b]` (one number is grey), or `xyz x [y z]` (converted to linear
/// sRGB); `spectral` curves are not supported (None, with a warning).
fn colour(at: At, key: &str, rest: &[u8], said: &mut Said) -> Result<Option<[f32; 3]>, UserError> {
    let mut words = wavefront::words(rest).peekable();
    let xyz = words.peek() == Some(&&b"xyz"[..]);
    if words.peek() == Some(&&b"spectral"[..]) {
        said.once(format!("{key} spectral"), at, format!("{key} spectral is not supported; the colour is left out"));
        return Ok(None);
    }
    if xyz {
        words.next();
    }
    let numbers = words
        .map(wavefront::number)
        .collect::<Result<Vec<f32>, String>>()
        .map_err(|e| at.error(format!("{key}: {e}")))?;
    let c = match numbers[..] {
        [g] => [g; 3],
        [r, g, b] => [r, g, b],
        _ => return Err(at.error(format!("{key} takes one number (grey) or three (r g b), got {}", numbers.len()))),
    };
    let c = if xyz { crate::colour::rgb_space::xyz_to_linear_srgb(c.map(f64::from)).map(|x| x as f32) } else { c };
    if c.iter().any(|x| !x.is_finite() || *x < 0.0) {
        return Err(at.error(format!("{key} must be finite and not negative")));
    }
    Ok(Some(c))
}

/// One number after the keyword (`d` may have `-halo` first).
fn scalar(at: At, key: &str, rest: &[u8]) -> Result<f32, UserError> {
    let word =
        wavefront::words(rest).find(|w| *w != b"-halo").ok_or_else(|| at.error(format!("{key} needs a number")))?;
    let x = wavefront::number(word).map_err(|e| at.error(format!("{key}: {e}")))?;
    if !x.is_finite() {
        return Err(at.error(format!("{key} must be finite")));
    }
    Ok(x)
}

/// The materials of the MTL file `rel` (relative to the scene's source). What cannot be applied
/// is added to `warnings`.
pub fn load(source: &Source, rel: &str, warnings: &mut Vec<String>) -> Result<Vec<MtlMaterial>, UserError> {
    let file = source.describe(rel);
    let text = wavefront::decode(source.read(rel, FileKind::Material)?);
    let mut said = Said { warnings, seen: HashSet::new() };
    let mut materials: Vec<MtlMaterial> = Vec::new();
    for (line, text) in Lines::new(&text) {
        let at = At { file: &file, line };
        let (key, rest) = wavefront::keyword(&text);
        if key.is_empty() || key[0] == b'#' {
            continue;
        }
        if key == b"newmtl" {
            materials.push(MtlMaterial {
                name: rest.to_vec(),
                phong: tobj::Material { name: wavefront::show(rest).into_owned(), ..Default::default() },
                diffuse_map: None,
                bump_map: None,
                normal_map: None,
                origin: format!("{file}:{line}"),
            });
            continue;
        }
        let keyword = wavefront::show(key).into_owned();
        let Some(m) = materials.last_mut() else {
            said.once(
                "before newmtl".into(),
                at,
                format!("`{keyword}` before any newmtl belongs to no material; ignored"),
            );
            continue;
        };
        let p = &mut m.phong;
        match key {
            b"Ka" => p.ambient = colour(at, &keyword, rest, &mut said)?.or(p.ambient),
            b"Kd" => p.diffuse = colour(at, &keyword, rest, &mut said)?.or(p.diffuse),
            b"Ks" => p.specular = colour(at, &keyword, rest, &mut said)?.or(p.specular),
            b"Ke" | b"Tf" => {
                colour(at, &keyword, rest, &mut said)?;
            }
            b"Ns" => {
                let n = scalar(at, "Ns", rest)?;
                if n < 0.0 {
                    return Err(at.error("Ns (the shininess) must not be negative"));
                }
                p.shininess = Some(n);
            }
            b"Ni" => p.optical_density = Some(scalar(at, "Ni", rest)?),
            b"d" => p.dissolve = Some(scalar(at, "d", rest)?),
            b"Tr" => p.dissolve = Some(1.0 - scalar(at, "Tr", rest)?),
            b"illum" => {
                let i = scalar(at, "illum", rest)?;
                p.illumination_model = ((0.0..=255.0).contains(&i) && i.fract() == 0.0).then_some(i as u8);
                if p.illumination_model.is_none() {
                    return Err(at.error(format!("illum takes an illumination model 0..=10, not {i}")));
                }
            }
            b"map_Kd" => m.diffuse_map = Some(map(at, &keyword, rest, rel, source, &mut said)?),
            b"map_Bump" | b"map_bump" | b"bump" => m.bump_map = Some(map(at, &keyword, rest, rel, source, &mut said)?),
            b"norm" => m.normal_map = Some(map(at, &keyword, rest, rel, source, &mut said)?),
            _ if key.starts_with(b"map_") || matches!(key, b"disp" | b"decal" | b"refl") => said.once(
                keyword.clone(),
                at,
                format!("`{keyword}` is not drawn by this renderer (only map_Kd, bump and norm are); ignored"),
            ),
            _ => {
                if said.seen.insert(format!("unread {keyword}")) {
                    crate::verbose!("{}", at.say(format!("`{keyword}` is not read (said once per file)")));
                }
            }
        }
    }
    Ok(materials)
}
