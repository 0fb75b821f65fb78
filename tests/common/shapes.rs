//! The analytic-shapes scene the ray tracer's scale and backend tests share: every analytic kind
//! (rotated, scaled non-uniformly, a mirror and a transparent sphere among them) on a square
//! floor under a point and a directional light, and whatever objects a test adds.

/// One object: shape, material (`a`, `b`, `mirror` or `glass`), position, and its other keys.
pub type Object = (&'static str, &'static str, [f32; 3], &'static str);

/// Every analytic kind, the ten objects each scene starts from.
pub const ANALYTIC: [Object; 10] = [
    ("sphere", "a", [-2.5, 0.5, 0.0], "scale = 0.5\n"),
    ("sphere", "mirror", [-1.2, 0.6, -1.0], "scale = 0.6\n"),
    ("sphere", "glass", [0.3, 0.5, 1.2], "scale = 0.5\n"),
    ("sphere", "b", [1.5, 0.4, 1.0], "scale = [0.6, 0.4, 0.3]\nrotate = [0.0, 30.0, 20.0]\n"),
    ("cube", "a", [2.6, 0.5, -0.5], "scale = 0.5\nrotate = [0.0, 40.0, 0.0]\n"),
    ("cylinder", "a", [-0.5, 0.5, 0.0], "scale = [0.3, 0.5, 0.3]\ncaps = true\n"),
    ("cone", "b", [0.8, 0.5, -0.6], "scale = [0.4, 0.5, 0.4]\ncaps = true\n"),
    (
        "torus",
        "a",
        [-1.8, 0.4, 1.5],
        "major_radius = 1.0\nminor_radius = 0.3\nscale = 0.5\nrotate = [60.0, 0.0, 10.0]\n",
    ),
    ("disc", "a", [2.0, 1.5, -2.0], "scale = 0.6\nrotate = [70.0, 0.0, 0.0]\n"),
    ("plane", "a", [-2.5, 1.2, -2.5], "scale = 0.6\nrotate = [80.0, 20.0, 0.0]\n"),
];

/// The scene's text: camera, lights, materials and floor, then `objects` in order.
pub fn scene(objects: impl IntoIterator<Item = Object>) -> String {
    let mut t = String::from(
        "[camera]\neye = [0.0, 2.5, 7.0]\nlook = [0.0, 0.3, 0.0]\nfov_y = 45.0\n\
         [render]\nbackground = [0.2, 0.2, 0.25]\nambient = [0.1, 0.1, 0.1]\n\
         [[light]]\nkind = \"point\"\nposition = [2.0, 4.0, 3.0]\nintensity = 20.0\n\
         [[light]]\nkind = \"directional\"\ndirection = [-0.4, -1.0, -0.3]\nintensity = 0.5\n\
         [[material]]\nname = \"a\"\ndiffuse = [0.8, 0.3, 0.2]\nspecular = [0.4, 0.4, 0.4]\n\
         [[material]]\nname = \"b\"\ndiffuse = [0.2, 0.4, 0.8]\n\
         [[material]]\nname = \"mirror\"\ndiffuse = [0.1, 0.1, 0.1]\nreflectivity = 0.8\n\
         [[material]]\nname = \"glass\"\ndiffuse = [0.2, 0.2, 0.2]\ntransparency = 0.7\n\
         [[object]]\nshape = \"plane\"\nmaterial = \"b\"\nscale = 5.0\n",
    );
    for (shape, material, at, more) in objects {
        t += &format!(
            "[[object]]\nshape = \"{shape}\"\nmaterial = \"{material}\"\ntranslate = [{}, {}, {}]\n{more}",
            at[0], at[1], at[2]
        );
    }
    t
}
