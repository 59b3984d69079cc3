# The truth kit: builds the test scenes in code, exports each as glTF (camera and a
# KHR_lights_punctual sun) and renders it with Cycles on the CPU: direct light only, and exactly
# one diffuse bounce, plus albedo, world normal and a region index per pixel.
#
#   blender -b --factory-startup -P tests/truth/make_truth.py -- [--scenes a,b] [--samples N]
#       [--seed S] [--out DIR] [--noise-check] [--two-bounces] [--sun-turns D1,D2,...]
#
# --two-bounces renders only <scene>/indirect2.exr, two diffuse bounces (for the GI's --bounces),
# and leaves the scene's other files as they are. --sun-turns renders the scene again with its
# sun turned about +Y by each of those degrees (as the engine's sun-step test turns it) in a
# scratch folder and writes only <scene>/sun_turns.json: the mean indirect luminance of each.
#
# Without --out it writes into tests/truth/<scene>/ (what the tests read). --noise-check renders
# every chosen scene twice with seeds 1 and 2 into a scratch folder and prints how much their
# indirect light differs (the kit's noise criterion: under 3 %). README.md in this folder has
# the conventions.
#
# Coordinates here are glTF's (metres, Y up, -Z forward); to_blender() maps them to Blender's Z-up
# axes, and the exporter maps them back.
import json
import math
import os
import shutil
import sys
import tempfile

import bpy
import mathutils

HERE = os.path.dirname(os.path.abspath(__file__))
WIDTH, HEIGHT = 320, 240


def to_blender(p):
    x, y, z = p
    return (x, -z, y)


def dir_to_blender(d):
    return mathutils.Vector(to_blender(d))


def sun_direction(elevation_deg, azimuth_deg):
    """Direction of travel (glTF axes) of a sun at `elevation_deg` above the horizon whose light
    travels towards azimuth `azimuth_deg`, measured from -Z (north) towards +X (east)."""
    e, a = math.radians(elevation_deg), math.radians(azimuth_deg)
    h = math.cos(e)
    return (h * math.sin(a), -math.sin(e), -h * math.cos(a))


class Kit:
    """A scene under construction: materials, quads grouped by (region, material), a camera and
    a sun. Every region becomes one object per material with the region's pass index, so the
    renderer's object-index pass is the region mask."""

    def __init__(self, name, description):
        self.name = name
        self.description = description
        self.materials = {}
        self.glossy = {}  # material -> roughness: metals whose light is all glossy
        self.faces = {}
        self.regions = {}
        self.groups = {}
        self.camera = None
        self.sun = None
        self.sky = None
        self.emissive = {}  # material -> radiance, W/(m^2 sr): emitters, black otherwise

    def material(self, name, rgb, metal_roughness=None):
        """A Lambert material, or with `metal_roughness` a metal of that (glTF) roughness: its
        base colour is its specular colour, and it reflects nothing diffusely."""
        self.materials[name] = tuple(rgb)
        if metal_roughness is not None:
            self.glossy[name] = metal_roughness
        return name

    def emitter(self, name, radiance):
        """A material that emits `radiance` (W/(m^2 sr) per channel) and reflects nothing. Cycles'
        emission is two-sided: make emitters the faces of closed boxes, so that only the face
        that shows emits into the scene."""
        self.materials[name] = (0.0, 0.0, 0.0)
        self.emissive[name] = tuple(radiance)
        return name

    def region(self, name):
        if name not in self.regions:
            self.regions[name] = len(self.regions) + 1
        return name

    def quad(self, corners, material, region):
        self.region(region)
        self.faces.setdefault((region, material), []).append(corners)

    def box(self, lo, hi, material, region, faces=None, yaw_deg=0.0, skip=()):
        """Axis-aligned box (rotated by yaw about its vertical axis). `faces` overrides the
        material and region of single faces: {'+x': (material, region), ...}."""
        faces = faces or {}
        cx, cz = 0.5 * (lo[0] + hi[0]), 0.5 * (lo[2] + hi[2])
        c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))

        def p(x, y, z):
            dx, dz = x - cx, z - cz
            return (cx + c * dx + s * dz, y, cz - s * dx + c * dz)

        x0, y0, z0 = lo
        x1, y1, z1 = hi
        # Corners counter-clockwise seen from outside.
        quads = {
            "-x": [p(x0, y0, z0), p(x0, y0, z1), p(x0, y1, z1), p(x0, y1, z0)],
            "+x": [p(x1, y0, z1), p(x1, y0, z0), p(x1, y1, z0), p(x1, y1, z1)],
            "-y": [p(x0, y0, z0), p(x1, y0, z0), p(x1, y0, z1), p(x0, y0, z1)],
            "+y": [p(x0, y1, z1), p(x1, y1, z1), p(x1, y1, z0), p(x0, y1, z0)],
            "-z": [p(x1, y0, z0), p(x0, y0, z0), p(x0, y1, z0), p(x1, y1, z0)],
            "+z": [p(x0, y0, z1), p(x1, y0, z1), p(x1, y1, z1), p(x0, y1, z1)],
        }
        for key, corners in quads.items():
            if key in skip:
                continue
            m, r = faces.get(key, (material, region))
            self.quad(corners, m, r)

    def look(self, position, target, vfov_deg):
        self.camera = {"position": position, "target": target, "vfov_deg": vfov_deg}

    def set_sun(self, elevation_deg, azimuth_deg, irradiance=math.pi, color=(1.0, 1.0, 1.0)):
        self.sun = {
            "elevation_deg": elevation_deg,
            "azimuth_deg": azimuth_deg,
            "irradiance_W_per_m2": irradiance,
            "color": color,
            "direction_of_travel": sun_direction(elevation_deg, azimuth_deg),
        }

    def group(self, name, regions):
        self.groups[name] = list(regions)


# ---- the scenes ---------------------------------------------------------------------------


def cornell():
    k = Kit(
        "cornell",
        "A 1 m Cornell-like box, open towards the camera, lit only by a sun through a 0.3 m "
        "square hole in the ceiling; red left wall, green right wall, two white blocks. The "
        "outside of the shell has albedo 0, so sunlight on it is not reflected.",
    )
    white = k.material("white", (0.73, 0.71, 0.68))
    red = k.material("red", (0.63, 0.065, 0.05))
    green = k.material("green", (0.14, 0.45, 0.091))
    black = k.material("exterior", (0.0, 0.0, 0.0))
    t = 0.02
    k.box((-0.5, -t, -1.0 - t), (0.5, 0.0, 0.0), black, "exterior", {"+y": (white, "floor")})
    k.box((-0.5, 0.0, -1.0 - t), (0.5, 1.0, -1.0), black, "exterior", {"+z": (white, "back")})
    k.box((-0.5 - t, -t, -1.0 - t), (-0.5, 1.0 + t, 0.0), black, "exterior",
          {"+x": (red, "red_wall")})
    k.box((0.5, -t, -1.0 - t), (0.5 + t, 1.0 + t, 0.0), black, "exterior",
          {"-x": (green, "green_wall")})
    # Ceiling with a hole of 0.3 m x 0.3 m at its centre: four slabs around it.
    h0, h1 = -0.15, 0.15
    zc = -0.5
    ceil = {"-y": (white, "ceiling")}
    y0, y1 = 1.0, 1.0 + t
    k.box((-0.5, y0, -1.0), (h0, y1, 0.0), black, "exterior", ceil)
    k.box((h1, y0, -1.0), (0.5, y1, 0.0), black, "exterior", ceil)
    k.box((h0, y0, -1.0), (h1, y1, zc + h0), black, "exterior", ceil)
    k.box((h0, y0, zc + h1), (h1, y1, 0.0), black, "exterior", ceil)
    k.box((-0.33, 0.0, -0.78), (-0.03, 0.6, -0.48), white, "tall_block", yaw_deg=17.0)
    k.box((0.05, 0.0, -0.45), (0.35, 0.3, -0.15), white, "short_block", yaw_deg=-17.0)
    k.look((0.0, 0.55, 1.35), (0.0, 0.42, -0.5), 40.0)
    # From behind the box (it cannot enter the open front): the patch falls on the
    # centre of the floor, in front of the blocks.
    k.set_sun(70.0, 200.0)
    return k


def divided():
    k = Kit(
        "divided",
        "A closed 6 m x 3 m x 4 m room split by a 0.12 m divider (2 % of its width) with a "
        "1.2 m doorway. The sun enters the left half through a skylight; the camera stands in "
        "the right (dark) half and sees the divider's dark face and, through the doorway, the "
        "lit half. The outside of the building is concrete (albedo 0.35).",
    )
    wall = k.material("white", (0.75, 0.74, 0.72))
    floor = k.material("floor", (0.55, 0.5, 0.42))
    orange = k.material("orange", (0.75, 0.42, 0.18))
    concrete = k.material("concrete", (0.35, 0.35, 0.35))
    t = 0.2
    X, H, D = 3.0, 3.0, 4.0
    # Floor slab and the four outer walls; the inner faces are regions of their half.
    k.box((-X - t, -t, -D - t), (0.0, 0.0, t), concrete, "exterior", {"+y": (floor, "lit_floor")})
    k.box((0.0, -t, -D - t), (X + t, 0.0, t), concrete, "exterior", {"+y": (floor, "dark_floor")})
    k.box((-X - t, 0.0, -D - t), (-X, H, t), concrete, "exterior", {"+x": (orange, "lit_walls")})
    k.box((X, 0.0, -D - t), (X + t, H, t), concrete, "exterior", {"+x": (concrete, "exterior"),
                                                                  "-x": (wall, "dark_walls")})
    for x0, x1, region in ((-X, 0.0, "lit_walls"), (0.0, X, "dark_walls")):
        k.box((x0, 0.0, -D - t), (x1, H, -D), concrete, "exterior", {"+z": (wall, region)})
        k.box((x0, 0.0, 0.0), (x1, H, t), concrete, "exterior", {"-z": (wall, region)})
    # Roof with a 1.2 m x 1.2 m skylight over the left half.
    s0, s1, z0, z1 = -2.0, -0.8, -2.6, -1.4
    for lo, hi, region in (
        ((-X - t, H, -D - t), (s0, H + t, t), "lit_ceiling"),
        ((s1, H, -D - t), (0.0, H + t, t), "lit_ceiling"),
        ((s0, H, -D - t), (s1, H + t, z0), "lit_ceiling"),
        ((s0, H, z1), (s1, H + t, t), "lit_ceiling"),
        ((0.0, H, -D - t), (X + t, H + t, t), "dark_ceiling"),
    ):
        k.box(lo, hi, concrete, "exterior", {"-y": (wall, region)})
    # The divider: 0.12 m thick, a doorway 1.2 m wide and 2.2 m high at z in [-3.2, -2.0].
    d = 0.06
    faces = {"+x": (wall, "divider_dark"), "-x": (wall, "divider_lit")}
    k.box((-d, 0.0, -D), (d, H, -3.2), wall, "door_reveal", faces)
    k.box((-d, 0.0, -2.0), (d, H, 0.0), wall, "door_reveal", faces)
    k.box((-d, 2.2, -3.2), (d, H, -2.0), wall, "door_reveal", faces)
    k.look((2.7, 1.6, -0.3), (-0.6, 1.1, -2.9), 62.0)
    # Travels west (-X) and a little north: the patch falls on the left half's floor and its
    # orange west wall, well away from the doorway.
    k.set_sun(58.0, 260.0)
    k.group("lit_half", ["lit_floor", "lit_walls", "lit_ceiling", "divider_lit"])
    k.group("dark_half", ["dark_floor", "dark_walls", "dark_ceiling", "divider_dark"])
    return k


def courtyard():
    k = Kit(
        "courtyard",
        "An open 24 m x 24 m courtyard: two-storey buildings on four sides, arcades (pillars "
        "and a roofed walkway) on the south and west sides, coloured cloth banners on the "
        "walls, sun at 62 degrees travelling north-east. No sky: the sun is the only light.",
    )
    stone = k.material("stone", (0.62, 0.58, 0.5))
    paving = k.material("paving", (0.5, 0.47, 0.42))
    plaster = k.material("plaster", (0.7, 0.66, 0.6))
    red = k.material("red_cloth", (0.7, 0.08, 0.06))
    blue = k.material("blue_cloth", (0.06, 0.12, 0.6))
    yellow = k.material("yellow_cloth", (0.75, 0.6, 0.08))
    R, H, T = 12.0, 9.0, 1.0  # court half-size, building height, wall thickness
    k.box((-R - 12, -0.5, -R - 12), (R + 12, 0.0, R + 12), paving, "floor")
    # Building blocks around the court (their court-facing faces are separate regions).
    k.box((-R - 8, 0.0, -R - 8), (R + 8, H, -R), plaster, "roofs", {"+z": (plaster, "north_wall")})
    k.box((-R - 8, 0.0, R + 3.5), (R + 8, H, R + 8), plaster, "roofs",
          {"-z": (plaster, "south_wall")})
    k.box((R, 0.0, -R), (R + 8, H, R + 3.5), plaster, "roofs", {"-x": (plaster, "east_wall")})
    k.box((-R - 8, 0.0, -R), (-R - 3.5, H, R + 3.5), plaster, "roofs",
          {"+x": (plaster, "west_wall")})
    # Arcades: a 3.5 m walkway under a 4 m high floor slab, pillars every 3 m.
    k.box((-R, 4.0, R), (R, 4.6, R + 3.5), stone, "arcade_ceiling",
          {"+y": (stone, "roofs"), "-z": (stone, "arcade_front")})
    k.box((-R, 4.6, R), (R, H, R + 3.5), plaster, "roofs", {"-z": (plaster, "south_wall")})
    k.box((-R - 3.5, 4.0, -R), (-R, 4.6, R + 3.5), stone, "arcade_ceiling",
          {"+y": (stone, "roofs"), "+x": (stone, "arcade_front")})
    k.box((-R - 3.5, 4.6, -R), (-R, H, R + 3.5), plaster, "roofs", {"+x": (plaster, "west_wall")})
    for i in range(9):
        x = -R + 1.5 + 3.0 * i
        k.box((x - 0.3, 0.0, R - 0.3), (x + 0.3, 4.0, R + 0.3), stone, "pillars")
        z = -R + 1.5 + 3.0 * i
        k.box((-R - 0.3, 0.0, z - 0.3), (-R + 0.3, 4.0, z + 0.3), stone, "pillars")
    # Banners: 2 m x 4 m cloth, 4 cm thick, 0.3 m off the walls: three on the sunlit east
    # wall, two on the shadowed wall above the south arcade.
    for z, cloth in ((-6.0, red), (0.0, blue), (6.0, yellow)):
        k.box((R - 0.34, 4.5, z - 1.0), (R - 0.3, 8.5, z + 1.0), cloth, "banners")
    for x, cloth in ((-4.0, yellow), (4.0, red)):
        k.box((x - 1.0, 4.8, R - 0.34), (x + 1.0, 8.8, R - 0.3), cloth, "banners")
    # From the north-west corner towards the south-east: the shadowed south wall and arcade on
    # the right, the sunlit east wall with its banners on the left, the sunlit court between.
    k.look((-9.0, 1.7, -9.5), (6.0, 3.5, 7.0), 62.0)
    # Travels north-east: the south and west walls and their arcades are in shadow, facing the
    # sunlit court.
    k.set_sun(62.0, 30.0)
    k.group("walls", ["north_wall", "south_wall", "east_wall", "west_wall"])
    return k


def courtyard_sky():
    k = courtyard()
    k.name = "courtyard_sky"
    k.description = (
        "The courtyard lit by a uniform white sky of radiance 1 W/(m^2 sr) alone (no sun): "
        "direct.exr is the sky's direct light, indirect.exr its one diffuse bounce.")
    k.set_sun(62.0, 30.0, irradiance=0.0)
    k.sky = {"radiance_W_per_m2_sr": [1.0, 1.0, 1.0]}
    return k


def gallery():
    k = Kit(
        "gallery",
        "A polished metal floor (roughness 0.3) in front of a sunlit wall, red on the left and "
        "blue on the right, with a white block before it that shades the wall's foot; white "
        "side walls, open above. The floor reflects only (metallic 1): its light is the glossy "
        "reflection of the walls, what Settings::glossy computes. No sky.",
    )
    metal = k.material("polished_metal", (0.9, 0.9, 0.9), metal_roughness=0.3)
    red = k.material("red_plaster", (0.7, 0.1, 0.08))
    blue = k.material("blue_plaster", (0.08, 0.15, 0.7))
    white = k.material("white_plaster", (0.75, 0.75, 0.72))
    k.box((-6.0, -0.3, -5.0), (6.0, 0.0, 6.0), metal, "floor")
    k.box((-6.0, 0.0, -5.5), (0.0, 4.0, -5.0), red, "back_wall")
    k.box((0.0, 0.0, -5.5), (6.0, 4.0, -5.0), blue, "back_wall")
    k.box((-6.5, 0.0, -5.5), (-6.0, 4.0, 6.0), white, "side_walls")
    k.box((6.0, 0.0, -5.5), (6.5, 4.0, 6.0), white, "side_walls")
    k.box((-0.6, 0.0, -3.2), (0.6, 2.2, -2.0), white, "block")
    k.look((0.5, 1.7, 5.0), (0.0, 0.6, -5.0), 55.0)
    # Travelling north, a little east: onto the back wall, the block's shadow on its foot.
    k.set_sun(35.0, 15.0)
    return k


def lamp():
    k = Kit(
        "lamp",
        "A closed 6 m x 3 m x 5 m room lit only by a 1.2 m square ceiling lamp (an emissive "
        "face of radiance (8, 7, 5.5) W/(m^2 sr) under a black box), no sun, no sky: direct.exr "
        "is the lamp's direct light, what the GI's emitters compute, and indirect.exr its one "
        "diffuse bounce. Red left wall, blue right wall, a white block under the lamp's edge.",
    )
    wall = k.material("white", (0.75, 0.74, 0.72))
    floor = k.material("floor", (0.55, 0.5, 0.42))
    red = k.material("red", (0.7, 0.12, 0.1))
    blue = k.material("blue", (0.12, 0.2, 0.7))
    black = k.material("black", (0.0, 0.0, 0.0))
    light = k.emitter("lamp", (8.0, 7.0, 5.5))
    t = 0.2
    X, H, D = 3.0, 3.0, 5.0
    k.box((-X - t, -t, -D - t), (X + t, 0.0, t), wall, "exterior", {"+y": (floor, "floor")})
    k.box((-X - t, H, -D - t), (X + t, H + t, t), wall, "exterior", {"-y": (wall, "ceiling")})
    k.box((-X - t, 0.0, -D - t), (-X, H, t), wall, "exterior", {"+x": (red, "left_wall")})
    k.box((X, 0.0, -D - t), (X + t, H, t), wall, "exterior", {"-x": (blue, "right_wall")})
    k.box((-X, 0.0, -D - t), (X, H, -D), wall, "exterior", {"+z": (wall, "back_wall")})
    k.box((-X, 0.0, 0.0), (X, H, t), wall, "exterior", {"-z": (wall, "front_wall")})
    # The lamp: a black box 0.1 m under the ceiling whose bottom face emits.
    k.box((-0.6, H - 0.1, -3.1), (0.6, H, -1.9), black, "lamp", {"-y": (light, "lamp")})
    k.box((0.3, 0.0, -3.4), (1.3, 1.0, -2.4), wall, "block")
    # From the front right corner: the lamp, the red wall, the back wall, the block, the floor.
    k.look((2.4, 1.7, -0.3), (-1.0, 1.3, -3.6), 62.0)
    k.set_sun(60.0, 0.0, irradiance=0.0)
    k.group("walls", ["left_wall", "right_wall", "back_wall", "front_wall"])
    return k


def town():
    k = Kit(
        "town",
        "An outdoor scene 800 m across: a 20 m street between 8-24 m buildings near the "
        "camera, and 40-70 m towers 150-350 m away at its end; sun at 35 degrees across the "
        "street, so one side is sunlit and the other in shadow.",
    )
    ground = k.material("asphalt", (0.25, 0.24, 0.23))
    brick = k.material("brick", (0.55, 0.3, 0.2))
    render = k.material("render", (0.72, 0.7, 0.64))
    glass = k.material("tower", (0.45, 0.48, 0.52))
    k.box((-400, -1.0, -400), (400, 0.0, 400), ground, "ground")
    heights = [12, 18, 9, 24, 15, 8, 20, 14]
    for i, h in enumerate(heights):
        z0 = -8.0 - 14.0 * i
        m = brick if i % 2 == 0 else render
        # West side (x < -10) faces east (+x), east side faces west (-x).
        k.box((-34.0, 0.0, z0 - 12.0), (-10.0, h, z0), m, "near_roofs",
              {"+x": (m, "west_facades")})
        h2 = heights[(i + 3) % len(heights)]
        k.box((10.0, 0.0, z0 - 12.0), (34.0, h2, z0), m, "near_roofs",
              {"-x": (m, "east_facades")})
    towers = [(-60, -180, 50), (20, -220, 70), (90, -160, 40), (-120, -300, 60), (60, -340, 65),
              (150, -260, 45)]
    for x, z, h in towers:
        k.box((x - 15.0, 0.0, z - 15.0), (x + 15.0, h, z + 15.0), glass, "towers")
    k.look((3.0, 1.8, 6.0), (0.0, 12.0, -160.0), 50.0)
    # Travels east-north-east: the east-side facades face the sun, the west-side ones (facing
    # east, away from it) are in shadow and get their light from the sunlit street and facades.
    k.set_sun(35.0, 70.0)
    return k


def plaza():
    k = Kit(
        "plaza",
        "Physical units: a 40 m plaza of houses on 10 km of ground, lit by a 1000 W/m^2 sun at "
        "45 degrees (glTF intensity 683000 lux).",
    )
    ground = k.material("ground", (0.3, 0.28, 0.24))
    white = k.material("white_render", (0.8, 0.78, 0.74))
    ochre = k.material("ochre", (0.7, 0.5, 0.25))
    k.box((-5000, -1.0, -5000), (5000, 0.0, 5000), ground, "ground")
    houses = [((-20, -30), (-6, -18), 10, white), ((-4, -32), (10, -20), 14, ochre),
              ((14, -28), (26, -10), 8, white), ((-28, -14), (-18, 4), 12, ochre),
              ((18, -6), (30, 8), 11, ochre)]
    for (x0, z0), (x1, z1), h, m in houses:
        k.box((x0, 0.0, z0), (x1, h, z1), m, "houses")
    k.box((-2.0, 0.0, -10.0), (2.0, 1.0, -6.0), white, "fountain")
    k.look((0.0, 1.7, 14.0), (0.0, 5.0, -20.0), 55.0)
    k.set_sun(45.0, 120.0, irradiance=1000.0)
    return k


SCENES = {"cornell": cornell, "divided": divided, "courtyard": courtyard, "town": town,
          "plaza": plaza, "courtyard_sky": courtyard_sky, "gallery": gallery, "lamp": lamp}

# Samples per pixel, chosen so that two seeds' indirect light differs by under 3 % (relative
# L1 over surface pixels, per pixel; --noise-check measures it). Measured at 1024 spp: cornell
# 9.1 %, divided 14.9 % (its dark half sees the light only through the doorway), courtyard
# 1.0 %, town 1.7 %, plaza 1.7 %; the noise falls as 1 / sqrt(samples).
SAMPLES = {"cornell": 12288, "divided": 28672, "courtyard": 1024, "town": 1024, "plaza": 1024,
           "courtyard_sky": 1024, "gallery": 1024, "lamp": 1024}


# ---- Blender scene ------------------------------------------------------------------------


def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def principled(name, rgb, metal_roughness=None):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*rgb, 1.0)
    metal = metal_roughness is not None
    bsdf.inputs["Roughness"].default_value = metal_roughness if metal else 1.0
    bsdf.inputs["Specular"].default_value = 0.0
    bsdf.inputs["Metallic"].default_value = 1.0 if metal else 0.0
    m.diffuse_color = (*rgb, 1.0)
    return m


def to_lambert(m):
    """Replaces a material's shader by a pure Lambert Diffuse BSDF of its base colour (the
    exporter only understands the Principled BSDF, whose diffuse part is not Lambert)."""
    nodes = m.node_tree.nodes
    bsdf = nodes["Principled BSDF"]
    rgb = tuple(bsdf.inputs["Base Color"].default_value)
    out = nodes["Material Output"]
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = rgb
    diffuse.inputs["Roughness"].default_value = 0.0
    m.node_tree.links.new(diffuse.outputs["BSDF"], out.inputs["Surface"])


def to_glossy(m, roughness):
    """Replaces a metal's shader by a GGX Glossy BSDF of its base colour and roughness (alpha =
    roughness^2 in Cycles as in glTF), without the Principled BSDF's Fresnel tint, which the
    engine's metals do not model either at these angles."""
    nodes = m.node_tree.nodes
    bsdf = nodes["Principled BSDF"]
    rgb = tuple(bsdf.inputs["Base Color"].default_value)
    out = nodes["Material Output"]
    glossy = nodes.new("ShaderNodeBsdfGlossy")
    glossy.distribution = "GGX"
    glossy.inputs["Color"].default_value = rgb
    glossy.inputs["Roughness"].default_value = roughness
    m.node_tree.links.new(glossy.outputs["BSDF"], out.inputs["Surface"])


def to_emission(m, radiance):
    """Replaces an emitter's shader by a pure Emission shader of that radiance (strength 1)."""
    nodes = m.node_tree.nodes
    out = nodes["Material Output"]
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = (*radiance, 1.0)
    emission.inputs["Strength"].default_value = 1.0
    m.node_tree.links.new(emission.outputs["Emission"], out.inputs["Surface"])


def build(kit):
    reset()
    scene = bpy.context.scene
    mats = {name: principled(name, rgb, kit.glossy.get(name))
            for name, rgb in kit.materials.items()}
    # What the exporter writes: emissiveFactor (the colour, peak 1) and
    # KHR_materials_emissive_strength (the peak).
    for name, radiance in kit.emissive.items():
        bsdf = mats[name].node_tree.nodes["Principled BSDF"]
        peak = max(radiance)
        bsdf.inputs["Emission"].default_value = (*(c / peak for c in radiance), 1.0)
        bsdf.inputs["Emission Strength"].default_value = peak
    for (region, material), quads in kit.faces.items():
        verts, faces = [], []
        for q in quads:
            faces.append(tuple(range(len(verts), len(verts) + 4)))
            verts.extend(to_blender(p) for p in q)
        mesh = bpy.data.meshes.new(f"{region}.{material}")
        mesh.from_pydata(verts, [], faces)
        mesh.update()
        mesh.materials.append(mats[material])
        obj = bpy.data.objects.new(f"{region}.{material}", mesh)
        obj.pass_index = kit.regions[region]
        scene.collection.objects.link(obj)

    cam = kit.camera
    cam_data = bpy.data.cameras.new("camera")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle_y = math.radians(cam["vfov_deg"])
    cam_data.clip_start = 0.05
    cam_data.clip_end = 20000.0
    cam_obj = bpy.data.objects.new("camera", cam_data)
    cam_obj.location = to_blender(cam["position"])
    forward = dir_to_blender(cam["target"]) - mathutils.Vector(to_blender(cam["position"]))
    cam_obj.rotation_euler = forward.to_track_quat("-Z", "Y").to_euler()
    scene.collection.objects.link(cam_obj)
    scene.camera = cam_obj

    sun = kit.sun
    light = bpy.data.lights.new("sun", "SUN")
    light.energy = sun["irradiance_W_per_m2"]
    light.color = sun["color"]
    light.angle = 0.0
    sun_obj = bpy.data.objects.new("sun", light)
    sun_obj.rotation_euler = dir_to_blender(sun["direction_of_travel"]).to_track_quat(
        "-Z", "Y").to_euler()
    scene.collection.objects.link(sun_obj)

    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    background = world.node_tree.nodes["Background"]
    if kit.sky:
        background.inputs["Color"].default_value = (*kit.sky["radiance_W_per_m2_sr"], 1.0)
        background.inputs["Strength"].default_value = 1.0
    else:
        background.inputs["Strength"].default_value = 0.0
    scene.world = world
    scene.render.resolution_x, scene.render.resolution_y = WIDTH, HEIGHT
    scene.render.resolution_percentage = 100
    return mats


def export_gltf(path):
    bpy.ops.export_scene.gltf(filepath=path, export_format="GLTF_SEPARATE", export_cameras=True,
                              export_lights=True, export_yup=True, export_apply=True)


def setup_render(samples, seed, folder, bounces=1):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = samples
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.seed = seed
    c.max_bounces = bounces
    c.diffuse_bounces = bounces
    c.glossy_bounces = 1  # a metal floor's reflection of the walls' direct light
    c.transmission_bounces = 0
    c.volume_bounces = 0
    c.transparent_max_bounces = 0
    c.caustics_reflective = False
    c.caustics_refractive = False
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    scene.render.film_transparent = True
    scene.render.threads_mode = "AUTO"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    layer = scene.view_layers[0]
    layer.use_pass_diffuse_direct = True
    layer.use_pass_diffuse_indirect = True
    layer.use_pass_diffuse_color = True
    layer.use_pass_glossy_indirect = True
    layer.use_pass_glossy_color = True
    layer.use_pass_normal = True
    layer.use_pass_object_index = True

    scene.use_nodes = True
    tree = scene.node_tree
    for n in list(tree.nodes):
        tree.nodes.remove(n)
    rl = tree.nodes.new("CompositorNodeRLayers")
    comp = tree.nodes.new("CompositorNodeComposite")
    tree.links.new(rl.outputs["Image"], comp.inputs["Image"])

    def output(name, socket, depth="16"):
        f = tree.nodes.new("CompositorNodeOutputFile")
        f.base_path = folder
        f.format.file_format = "OPEN_EXR"
        f.format.color_depth = depth
        f.format.exr_codec = "ZIP"
        f.format.color_mode = "RGB"
        f.file_slots[0].path = name + "_"
        tree.links.new(socket, f.inputs[0])

    def multiply(a, b):
        m = tree.nodes.new("CompositorNodeMixRGB")
        m.blend_type = "MULTIPLY"
        m.inputs[0].default_value = 1.0
        tree.links.new(a, m.inputs[1])
        tree.links.new(b, m.inputs[2])
        return m.outputs[0]

    col = rl.outputs["DiffCol"]
    output("direct", multiply(rl.outputs["DiffDir"], col))
    glossy = multiply(rl.outputs["GlossInd"], rl.outputs["GlossCol"])
    add = tree.nodes.new("CompositorNodeMixRGB")
    add.blend_type = "ADD"
    add.inputs[0].default_value = 1.0
    tree.links.new(multiply(rl.outputs["DiffInd"], col), add.inputs[1])
    tree.links.new(glossy, add.inputs[2])
    output("indirect", add.outputs[0])
    output("glossy", glossy)
    output("albedo", col)
    # Blender's world normal (Z up) into glTF axes: (x, y, z) -> (x, z, -y).
    sep = tree.nodes.new("CompositorNodeSepRGBA")
    tree.links.new(rl.outputs["Normal"], sep.inputs[0])
    neg = tree.nodes.new("CompositorNodeMath")
    neg.operation = "MULTIPLY"
    neg.inputs[1].default_value = -1.0
    tree.links.new(sep.outputs["G"], neg.inputs[0])
    comb = tree.nodes.new("CompositorNodeCombRGBA")
    tree.links.new(sep.outputs["R"], comb.inputs["R"])
    tree.links.new(sep.outputs["B"], comb.inputs["G"])
    tree.links.new(neg.outputs[0], comb.inputs["B"])
    output("normal", comb.outputs[0])
    output("index", rl.outputs["IndexOB"], depth="32")


def render(folder):
    bpy.context.scene.render.filepath = os.path.join(folder, "combined.png")
    bpy.ops.render.render(write_still=False)
    for name in ("direct", "indirect", "glossy", "albedo", "normal", "index"):
        produced = os.path.join(folder, f"{name}_0001.exr")
        if not os.path.exists(produced):
            produced = os.path.join(folder, f"{name}_0000.exr")
        os.replace(produced, os.path.join(folder, f"{name}.exr"))


def read_exr_luminance(path):
    img = bpy.data.images.load(path)
    px = list(img.pixels)
    bpy.data.images.remove(img)
    return [0.2126 * px[i] + 0.7152 * px[i + 1] + 0.0722 * px[i + 2]
            for i in range(0, len(px), 4)]


def info(kit, samples, seed):
    cam = kit.camera
    return {
        "name": kit.name,
        "description": kit.description,
        "resolution": [WIDTH, HEIGHT],
        "samples": samples,
        "seed": seed,
        "renderer": f"Blender {bpy.app.version_string} Cycles (CPU), pure Lambert" +
                    (" and GGX metals" if kit.glossy else "") + ", exactly one bounce, " +
                    ("a uniform sky" if kit.sky else "no sky") +
                    (", emissive surfaces" if kit.emissive else "") +
                    ", box filter 1 px, no denoising",
        "camera": {"position": cam["position"], "target": cam["target"],
                   "vertical_fov_deg": cam["vfov_deg"], "aspect": WIDTH / HEIGHT},
        "sun": kit.sun,
        "sky": kit.sky,
        "emitters": {n: {"radiance_W_per_m2_sr": list(rgb)} for n, rgb in kit.emissive.items()}
        or None,
        "materials": {n: ({"albedo": rgb} if n not in kit.glossy else
                          {"specular": rgb, "metallic": 1.0, "roughness": kit.glossy[n]})
                      for n, rgb in kit.materials.items()},
        "glossy": bool(kit.glossy),
        "regions": kit.regions,
        "groups": kit.groups,
        "files": {
            "gltf": f"{kit.name}.gltf",
            "direct": "direct.exr (direct light only: the sun's, and the sky's or the "
                      "emitters' where there are any; linear, half float)",
            "indirect": "indirect.exr (exactly one bounce, direct excluded: diffuse, and glossy "
                        "off metals)",
            "glossy": "glossy.exr (the glossy part of indirect.exr: metals' reflections of "
                      "the directly lit scene)",
            "albedo": "albedo.exr (diffuse colour at the first hit)",
            "normal": "normal.exr (world normal at the first hit, glTF axes)",
            "index": "index.exr (region index in every channel, 0 = no surface; see regions)",
        },
    }


def to_render_shaders(kit, mats):
    """After the export: every material's shader as Cycles renders it (Lambert, GGX metal or
    emission)."""
    for material, m in mats.items():
        if material in kit.emissive:
            to_emission(m, kit.emissive[material])
        elif material in kit.glossy:
            to_glossy(m, kit.glossy[material])
        else:
            to_lambert(m)


def make_two_bounces(name, out_root, samples, seed):
    """Renders the scene's indirect light of exactly two diffuse bounces (the first and the
    second: Cycles' diffuse indirect pass with max 2 bounces) into <scene>/indirect2.exr, beside
    the kit's other files, which it leaves as they are. The second bounce alone is indirect2.exr
    minus indirect.exr (the scorer subtracts)."""
    kit = SCENES[name]()
    folder = os.path.join(out_root, name)
    os.makedirs(folder, exist_ok=True)
    mats = build(kit)
    to_render_shaders(kit, mats)
    scratch = tempfile.mkdtemp(prefix="truth-2b-")
    setup_render(samples, seed, scratch, bounces=2)
    render(scratch)
    os.replace(os.path.join(scratch, "indirect.exr"), os.path.join(folder, "indirect2.exr"))
    shutil.rmtree(scratch)
    print(f"truth kit: {name} two bounces -> {folder}/indirect2.exr ({samples} spp, seed {seed})",
          flush=True)


def make(name, out_root, samples, seed, sun_turn=0.0):
    kit = SCENES[name]()
    if sun_turn:
        # Turned about +Y by `sun_turn` degrees, as glm::rotate turns it in the engine's test:
        # the azimuth (from -Z towards +X) falls by as much.
        sun = kit.sun
        kit.set_sun(sun["elevation_deg"], sun["azimuth_deg"] - sun_turn,
                    sun["irradiance_W_per_m2"], sun["color"])
    folder = os.path.join(out_root, name)
    os.makedirs(folder, exist_ok=True)
    mats = build(kit)
    export_gltf(os.path.join(folder, f"{name}.gltf"))
    to_render_shaders(kit, mats)
    setup_render(samples, seed, folder)
    render(folder)
    with open(os.path.join(folder, "scene.json"), "w") as f:
        json.dump(info(kit, samples, seed), f, indent=2)
    print(f"truth kit: {name} -> {folder} ({samples} spp, seed {seed})", flush=True)


def sun_turns(name, out_root, samples, seed, turns):
    """<out_root>/<name>/sun_turns.json: the mean indirect luminance over all pixels (what the
    engine's sun-step test averages) with the sun turned by each of `turns` degrees."""
    scratch = tempfile.mkdtemp(prefix="truth-turns-")
    means = []
    for t in turns:
        make(name, scratch, samples, seed, t)
        lum = read_exr_luminance(os.path.join(scratch, name, "indirect.exr"))
        means.append(sum(lum) / len(lum))
    shutil.rmtree(scratch)
    folder = os.path.join(out_root, name)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "sun_turns.json"), "w") as f:
        json.dump({"description": "mean indirect luminance over all pixels, W/(m^2 sr), with "
                                  "the sun turned about +Y (glTF axes) by each turn",
                   "samples": samples, "seed": seed, "turns_deg": turns,
                   "indirect_mean": means}, f, indent=2)
    print(f"truth kit: {name} sun turns {turns} -> {folder}/sun_turns.json", flush=True)


def noise_check(names, samples_override):
    scratch = tempfile.mkdtemp(prefix="truth-noise-")
    for name in names:
        samples = samples_override or SAMPLES[name]
        lum = []
        # What the engine is scored against: the one bounce, or the direct light of a scene
        # lit by a sky or emitters alone.
        kit = SCENES[name]()
        scored = "direct.exr" if kit.sky or kit.emissive else "indirect.exr"
        for seed in (1, 2):
            out = os.path.join(scratch, f"seed{seed}")
            make(name, out, samples, seed)
            lum.append(read_exr_luminance(os.path.join(out, name, scored)))
            mask = read_exr_luminance(os.path.join(out, name, "index.exr"))
        a, b = lum
        surface = [i for i, m in enumerate(mask) if m > 0.5]
        diff = sum(abs(a[i] - b[i]) for i in surface)
        total = sum(0.5 * (a[i] + b[i]) for i in surface)
        mean_a = sum(a[i] for i in surface)
        mean_b = sum(b[i] for i in surface)
        print(f"noise {name}: {samples} spp, seeds 1 and 2 differ by {100 * diff / total:.2f} % "
              f"per pixel (relative L1), {100 * abs(mean_a - mean_b) / total:.3f} % in the mean",
              flush=True)
    shutil.rmtree(scratch)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    names, samples, seed, out, check, two = list(SCENES), 0, 1, HERE, False, False
    turns = None
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == "--scenes":
            names = argv[i + 1].split(",")
            i += 1
        elif a == "--samples":
            samples = int(argv[i + 1])
            i += 1
        elif a == "--seed":
            seed = int(argv[i + 1])
            i += 1
        elif a == "--out":
            out = os.path.abspath(argv[i + 1])
            i += 1
        elif a == "--sun-turns":
            turns = [float(t) for t in argv[i + 1].split(",")]
            i += 1
        elif a == "--noise-check":
            check = True
        elif a == "--two-bounces":
            two = True
        else:
            raise SystemExit(f"make_truth.py: unknown argument '{a}' (see the header)")
        i += 1
    unknown = [n for n in names if n not in SCENES]
    if unknown:
        raise SystemExit(f"make_truth.py: unknown scene(s) {unknown}; choose from {list(SCENES)}")
    if check:
        noise_check(names, samples)
        return
    for name in names:
        if turns:
            sun_turns(name, out, samples or SAMPLES[name], seed, turns)
        elif two:
            make_two_bounces(name, out, samples or SAMPLES[name], seed)
        else:
            make(name, out, samples or SAMPLES[name], seed)


main()
