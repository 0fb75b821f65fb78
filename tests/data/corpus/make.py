"""Writes the OBJ/MTL corpus of this folder (README.md says what each file shows). Run it from
here to regenerate; the files are committed, so the tests need no Python."""
import io, math, os
from PIL import Image


def write(name, text, encoding="utf-8", newline="\n"):
    if isinstance(text, bytes):
        data = text.replace(b"\n", newline.encode())
    else:
        data = text.replace("\n", newline).encode(encoding)
    with open(name, "wb") as f:
        f.write(data)


# A ring with a slit, one 34-corner face (17 outer corners counter-clockwise, 17 inner back),
# as exporters write a flat annulus cut open; in the z = 0 plane, facing +z.
outer = [(math.cos(math.radians(a)), math.sin(math.radians(a))) for a in [10 + 340 * i / 16 for i in range(17)]]
inner = [(0.5 * x, 0.5 * y) for x, y in reversed(outer)]
ring = "# A flat ring cut open by a slit: one concave face of 34 corners.\n"
ring += "".join(f"v {x:.6f} {y:.6f} 0\n" for x, y in outer + inner)
ring += "vn 0 0 1\n"
ring += "f " + " ".join(f"{i}//1" for i in range(1, 35)) + "\n"
write("concave-ring.obj", ring)

write("l-shape.obj", "# An L of six corners: a fan from corner 1 would cover the notch.\n"
      "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n")

write("keyhole.obj", "# A square with a square hole, the hole bridged to the outline (corners 1 and 5 repeat):\n"
      "# the face touches itself along the bridge but never crosses.\n"
      "v 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nv 1 1 0\nv 1 3 0\nv 3 3 0\nv 3 1 0\n"
      "f 1 2 3 4 1 5 6 7 8 5\n")

write("bowtie.obj", "# A quad whose edges cross (a figure of eight): no inside to triangulate.\n"
      "v 0 0 0\nv 2 2 0\nv 2 0 0\nv 0 2 0\n"
      "f 1 2 3\n"
      "f 1 2 3 4\n")

quad = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
quad_face = "f 1/1/1 2/2/1 3/3/1 4/4/1\n"

# Encodings.
write("utf16le-bom.obj", "\ufeff# UTF-16 (little-endian, with its byte-order mark), as some Windows tools write.\n"
      "# Gr\u00fc\u00dfe: not ASCII.\n" + quad + quad_face, encoding="utf-16-le", newline="\r\n")
write("utf8-bom.obj", "\ufeffv -1 -1 0\nv 1 -1 0\nv 1 1 0\nf 1 2 3\n")
write("latin1-names.obj", ("# Terr\u00e6n: Latin-1, not UTF-8 (0xE6 alone).\nmtllib latin1-names.mtl\n" + quad +
      "usemtl Terraind\u00e6k\n" + quad_face).encode("latin-1"))
write("latin1-names.mtl", "# \u00c6 in a comment and a name, in Latin-1.\nnewmtl Terraind\u00e6k\nKa 0 0.6 0\nKd 0 0 0\n"
      .encode("latin-1"))

# Line ends and continuation.
write("crlf.obj", "# Windows line ends.\n" + quad + quad_face, newline="\r\n")
write("cr-only.obj", "# Classic Mac OS line ends (CR alone).\n" + quad + quad_face, newline="\r")
write("line-continuation.obj", "# A face continued on the next line with a backslash (OBJ's rule).\n" + quad +
      "f 1/1/1 2/2/1 \\\n  3/3/1 4/4/1\n")

# What other exporters write.
write("exporter-extras.obj", "# Groups, objects, smoothing groups, inline comments, vertex colours (MeshLab),\n"
      "# 3-component texture coordinates, negative (relative) indices and a polyline.\n"
      "o thing\ng side_a\ns 1\n"
      "v -1 -1 0 1 0 0\nv 1 -1 0 0 1 0\nv 1 1 0 0 0 1\nv -1 1 0 1 1 1\n"
      "vt 0 0 0\nvt 1 0 0\nvt 1 1 0\nvt 0 1 0\nvn 0 0 1 # the front\n"
      "f -4/-4/-1 -3/-3/-1 -2/-2/-1 -1/-1/-1 # a quad\n"
      "s off\ng side_b\nl 1 2 3\n")
write("w-zero.obj", "# A homogeneous w of 0 on line 3.\nv 0 0 0 1\nv 1 0 0 0\nv 0 1 0\nf 1 2 3\n")
write("decimal-comma.obj", "# A locale's decimal comma on line 3.\nv 0 0 0\nv 1,5 0 0\nv 0 1 0\nf 1 2 3\n")

# Materials.
write("empty-names.obj", "# Blender writes an empty name where a slot has no material.\nmtllib empty-names.mtl\n" + quad +
      "usemtl \n" + quad_face)
write("empty-names.mtl", "newmtl \nKa 0.6 0 0\nKd 0 0 0\n")
write("undefined-material.obj", "mtllib undefined-material.mtl\n" + quad + "usemtl nowhere\n" + quad_face)
write("undefined-material.mtl", "newmtl somewhere\nKd 1 0 0\n")
write("ns-zero.obj", "mtllib ns-zero.mtl\n" + quad + "usemtl dull\n" + quad_face)
write("ns-zero.mtl", "# Ns 0 with a strong Ks: (R.V)^0 = 1, a highlight over the whole lit side.\n"
      "newmtl dull\nKd 0.2 0.2 0.2\nKs 0.9 0.9 0.9\nNs 0\n")
write("bad-number.obj", "mtllib bad-number.mtl\n" + quad + "usemtl a\n" + quad_face)
write("bad-number.mtl", "newmtl a\nKd 0.5 0.5 0.5\nNs shiny\n")

# Texture paths and map options.
three = ("v -3 -1 0\nv -1 -1 0\nv -1 1 0\nv -3 1 0\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
         "v 1 -1 0\nv 3 -1 0\nv 3 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n")
write("windows-paths.obj", "mtllib windows-paths.mtl\n" + three +
      "usemtl spider\nf 1/1/1 2/2/1 3/3/1 4/4/1\nusemtl brick\nf 5/1/1 6/2/1 7/3/1 8/4/1\n"
      "usemtl elsewhere\nf 9/1/1 10/2/1 11/3/1 12/4/1\n")
write("windows-paths.mtl", "# Written on Windows: backslashes, and a drive path that is not on this machine.\n"
      "newmtl spider\nKa 1 1 1\nKd 0 0 0\nmap_Kd .\\SpiderTex.png\n"
      "newmtl brick\nKa 1 1 1\nKd 0 0 0\nmap_Kd textures\\Brick.png\n"
      "newmtl elsewhere\nKa 1 1 1\nKd 0 0 0\nmap_Kd C:\\Users\\someone\\Desktop\\SpiderTex.png\n", newline="\r\n")
write("map-options.obj", "mtllib map-options.mtl\n" + quad + "usemtl tiled\n" + quad_face)
write("map-options.mtl", "newmtl tiled\nKa 1 1 1\nKd 0 0 0\n"
      "map_Kd -s 2 2 1 -o 0.5 0 0 -clamp on -mm 0 1 -blendu off SpiderTex.png\n"
      "bump -bm 0.5 -imfchan l SpiderTex.png\n")
write("truncated-jpeg.obj", "mtllib truncated-jpeg.mtl\n" + quad + "usemtl cut\n" + quad_face)
write("truncated-jpeg.mtl", "newmtl cut\nKa 1 1 1\nKd 0 0 0\nmap_Kd truncated.jpg\n")

# Two colours, left and right, so that a texture offset or scale shows.
img = Image.new("RGB", (8, 8))
for y in range(8):
    for x in range(8):
        img.putpixel((x, y), (220, 40, 40) if x < 4 else (40, 40, 220))
img.save("SpiderTex.png")
os.makedirs("textures", exist_ok=True)
Image.new("RGB", (4, 4), (40, 200, 40)).save("textures/Brick.png")
# A 128x128 JPEG cut in half: its lower half is missing.
buf = io.BytesIO()
stripes = Image.new("RGB", (128, 128))
for y in range(128):
    for x in range(128):
        stripes.putpixel((x, y), (40 + x, 160 if (x // 8 + y // 8) % 2 else 60, 40 + y))
stripes.save(buf, "JPEG", quality=90)
jpeg = buf.getvalue()
write("truncated.jpg", jpeg[: len(jpeg) // 2])
