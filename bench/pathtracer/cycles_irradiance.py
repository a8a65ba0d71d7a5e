# Blender (Cycles) side of bench/pathtracer/ambient_vs_cycles.py: renders a lat-long panorama of
# the incoming radiance at each probe position of a glTF world (Lambertian materials of the
# glTF's base colour, a sun lamp and the sky map `meridian sky` wrote, N diffuse bounces) and
# integrates it into the irradiance facing given normals:
#     E(n) = sum over pixels of L(w) max(0, n . w) dOmega,  dOmega = (2 pi / W)(pi / H) cos(elevation)
# The sun lamp is not seen by camera rays, so E is the light that arrives from the sky and from
# surfaces: what the renderer's probes and sky set stand for (docs/baker.md, "Against Cycles").
#
# Run: blender -b --factory-startup -P cycles_irradiance.py -- CONFIG.json
# CONFIG: {"scene": GLB, "out": JSON, "width": W, "spp": S, "bounces": N, "normals": [[x,y,z]..],
#          "probes": [{"id": .., "position": [x,y,z]}..],
#          "times": [{"hour": h, "sky_map": EXR, "direction": [..], "irradiance": [r,g,b],
#                     "angular_radius": rad, "ambient_cube": [[r,g,b] x 6]}..]}
import json
import math
import os
import sys
import tempfile
import time

import bpy

cfg = json.load(open(sys.argv[sys.argv.index("--") + 1]))
W = int(cfg["width"])
H = W // 2
tmp = tempfile.mkdtemp(prefix="meridian-cycles-")


def fail(message):
    print("cycles_irradiance: " + message, file=sys.stderr)
    sys.exit(1)


def clear_scene():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)


def import_world(path):
    # Debian 12's Blender 3.4 glTF importer still uses numpy.bool, which its numpy 1.24 removed
    # (it was an alias of bool): restore the alias before the importer loads.
    import numpy
    if not hasattr(numpy, "bool") or numpy.bool is not bool:
        try:
            numpy.bool
        except AttributeError:
            numpy.bool = bool
    bpy.ops.import_scene.gltf(filepath=path)
    # The glTF's punctual lights (lanterns) and cameras are not part of the baked light.
    for obj in list(bpy.data.objects):
        if obj.type in {"LIGHT", "CAMERA"}:
            bpy.data.objects.remove(obj, do_unlink=True)
    # Every material becomes Lambertian with the glTF's base colour (what the baker reads:
    # core/world.cpp sampleBaseColor); emission and specular are not in the probes' light.
    for mat in bpy.data.materials:
        if not mat.use_nodes:
            continue
        nodes, links = mat.node_tree.nodes, mat.node_tree.links
        principled = next((n for n in nodes if n.type == "BSDF_PRINCIPLED"), None)
        output = next((n for n in nodes if n.type == "OUTPUT_MATERIAL"), None)
        if principled is None or output is None:
            fail("material %s has no Principled BSDF and output" % mat.name)
        diffuse = nodes.new("ShaderNodeBsdfDiffuse")
        diffuse.inputs["Roughness"].default_value = 0.0
        base = principled.inputs["Base Color"]
        if base.is_linked:
            links.new(base.links[0].from_socket, diffuse.inputs["Color"])
        else:
            diffuse.inputs["Color"].default_value = base.default_value
        if principled.inputs["Alpha"].is_linked:
            fail("material %s is alpha-tested: not supported by this bench" % mat.name)
        links.new(diffuse.outputs["BSDF"], output.inputs["Surface"])
    meshes = [o for o in bpy.data.objects if o.type == "MESH"]
    if not meshes:
        fail("%s holds no mesh" % path)
    return meshes


def world_nodes(kind, sky_map=None):
    """The world shader: the sky map looked up by its own lat-long formula (azimuth from +X
    towards +Y, elevation +90 degrees at the top row: docs/sky.md), or the ray direction
    itself encoded as (d + 1) / 2, which tells each panorama pixel's direction."""
    world = bpy.data.worlds.get("meridian") or bpy.data.worlds.new("meridian")
    world.use_nodes = True
    nt = world.node_tree
    nt.nodes.clear()
    coord = nt.nodes.new("ShaderNodeTexCoord")
    out = nt.nodes.new("ShaderNodeOutputWorld")
    bg = nt.nodes.new("ShaderNodeBackground")
    bg.inputs["Strength"].default_value = 1.0
    nt.links.new(bg.outputs["Background"], out.inputs["Surface"])
    direction = coord.outputs["Generated"]
    if kind == "black":
        bg.inputs["Color"].default_value = (0.0, 0.0, 0.0, 1.0)
    elif kind == "uniform":
        # Radiance 1 above the horizon, 0 below: the sky the probes' sky set is baked for.
        sep = nt.nodes.new("ShaderNodeSeparateXYZ")
        nt.links.new(direction, sep.inputs[0])
        above = nt.nodes.new("ShaderNodeMath")
        above.operation = "GREATER_THAN"
        above.inputs[1].default_value = 0.0
        nt.links.new(sep.outputs["Z"], above.inputs[0])
        nt.links.new(above.outputs[0], bg.inputs["Color"])
    elif kind == "direction":
        half = nt.nodes.new("ShaderNodeVectorMath")
        half.operation = "MULTIPLY_ADD"
        half.inputs[1].default_value = (0.5, 0.5, 0.5)
        half.inputs[2].default_value = (0.5, 0.5, 0.5)
        nt.links.new(direction, half.inputs[0])
        nt.links.new(half.outputs["Vector"], bg.inputs["Color"])
    else:
        sep = nt.nodes.new("ShaderNodeSeparateXYZ")
        nt.links.new(direction, sep.inputs[0])

        def math_node(op, a, b=None, value=None):
            n = nt.nodes.new("ShaderNodeMath")
            n.operation = op
            for i, x in enumerate((a, b)):
                if x is None:
                    continue
                if isinstance(x, (int, float)):
                    n.inputs[i].default_value = x
                else:
                    nt.links.new(x, n.inputs[i])
            return n.outputs[0]

        phi = math_node("ARCTAN2", sep.outputs["Y"], sep.outputs["X"])
        u = math_node("FRACT", math_node("DIVIDE", phi, 2.0 * math.pi))
        v = math_node("ADD", math_node("DIVIDE", math_node("ARCSINE", sep.outputs["Z"]), math.pi), 0.5)
        uv = nt.nodes.new("ShaderNodeCombineXYZ")
        nt.links.new(u, uv.inputs["X"])
        nt.links.new(v, uv.inputs["Y"])
        tex = nt.nodes.new("ShaderNodeTexImage")
        tex.image = bpy.data.images.load(sky_map, check_existing=True)
        tex.image.colorspace_settings.name = "Non-Color"
        tex.interpolation = "Linear"
        tex.extension = "EXTEND"
        nt.links.new(uv.outputs["Vector"], tex.inputs["Vector"])
        nt.links.new(tex.outputs["Color"], bg.inputs["Color"])
    # The sky's importance map is rebuilt at every render (one per probe); 256 texels across
    # sample a smooth sky as well as the default and cost a tenth of the time.
    world.cycles.sampling_method = "MANUAL"
    world.cycles.sample_map_resolution = 256
    bpy.context.scene.world = world


def setup_render(spp, bounces):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = spp
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.max_bounces = bounces
    c.diffuse_bounces = bounces
    c.glossy_bounces = 0
    c.transmission_bounces = 0
    c.volume_bounces = 0
    c.transparent_max_bounces = 0
    c.caustics_reflective = False
    c.caustics_refractive = False
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    scene.render.resolution_x = W
    scene.render.resolution_y = H
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.image_settings.color_mode = "RGB"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.display_settings.display_device = "sRGB"
    scene.sequencer_colorspace_settings.name = "Linear"
    cam_data = bpy.data.cameras.new("panorama")
    cam_data.type = "PANO"
    if hasattr(cam_data, "panorama_type"):
        cam_data.panorama_type = "EQUIRECTANGULAR"
    else:
        cam_data.cycles.panorama_type = "EQUIRECTANGULAR"
    cam = bpy.data.objects.new("panorama", cam_data)
    scene.collection.objects.link(cam)
    # Camera space = world space for the panorama's directions; the direction pass below
    # measures them rather than assuming Cycles' convention.
    cam.rotation_euler = (math.pi / 2, 0.0, 0.0)
    scene.camera = cam
    return cam


def render_pixels(name):
    path = os.path.join(tmp, name + ".exr")
    bpy.context.scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(path, check_existing=False)
    if img.size[0] != W or img.size[1] != H:
        fail("render %s is %dx%d, not %dx%d" % (name, img.size[0], img.size[1], W, H))
    px = list(img.pixels[:])
    channels = img.channels
    bpy.data.images.remove(img)
    os.remove(path)
    return px, channels


def measure_directions(meshes):
    """Each pixel's direction, from a render of the direction-coded world with the world's
    meshes hidden; and its solid angle (the lat-long cell at its elevation)."""
    for m in meshes:
        m.hide_render = True
    world_nodes("direction")
    scene = bpy.context.scene
    spp = scene.cycles.samples
    scene.cycles.samples = 1
    scene.cycles.filter_width = 0.01  # the pixel centre
    px, ch = render_pixels("directions")
    scene.cycles.samples = spp
    scene.cycles.filter_width = 1.0
    for m in meshes:
        m.hide_render = False
    dirs = []
    for i in range(W * H):
        d = [2.0 * px[i * ch + k] - 1.0 for k in range(3)]
        n = math.sqrt(sum(x * x for x in d))
        if not (0.9 < n < 1.1):
            fail("direction pass: pixel %d decodes to a vector of length %.3f" % (i, n))
        dirs.append([x / n for x in d])
    # The panorama's pole: the mean direction of its first row, whichever way Cycles orients
    # it. Each pixel's solid angle is the lat-long cell at its elevation from that pole.
    pole = [sum(dirs[x][k] for x in range(W)) for k in range(3)]
    norm = math.sqrt(sum(x * x for x in pole))
    pole = [x / norm for x in pole]
    cell = (2.0 * math.pi / W) * (math.pi / H)
    omega, total, worst = [], 0.0, 0.0
    for y in range(H):
        row = [sum(dirs[y * W + x][k] * pole[k] for k in range(3)) for x in range(W)]
        worst = max(worst, max(row) - min(row))
        for s in row:
            w = cell * math.sqrt(max(0.0, 1.0 - s * s))
            omega.append(w)
            total += w
    if worst > 1e-3:
        fail("direction pass: rows are not of constant elevation (spread %.4f)" % worst)
    if abs(total - 4.0 * math.pi) > 0.01 * 4.0 * math.pi:
        fail("direction pass: the pixels' solid angles sum to %.4f, not 4 pi" % total)
    print("cycles: panorama pole (%.3f, %.3f, %.3f)" % tuple(pole), flush=True)
    return dirs, omega


def integrate(px, ch, dirs, omega, normals):
    """One pass over a panorama: for each normal n the true irradiance
    E(n) = sum L(w) max(0, n . w) dOmega, and the irradiance of the radiance's SH projection up
    to l = 1 (Ramamoorthi and Hanrahan 2001: A0 = pi, A1 = 2 pi / 3), E1(n) = Phi / 4 + V . n / 2
    with Phi = int L dw and V = int L w dw, clamped at 0 as the bake stores it: what an SH L1
    bake's 4 values hold (shaders/shared/basis.h kBasisSh1)."""
    true = [[0.0, 0.0, 0.0] for _ in normals]
    phi = [0.0, 0.0, 0.0]
    vec = [[0.0] * 3 for _ in range(3)]  # vec[c][axis]
    for i in range(W * H):
        d, w, base = dirs[i], omega[i], i * ch
        L = (px[base] * w, px[base + 1] * w, px[base + 2] * w)
        for c in range(3):
            phi[c] += L[c]
            vec[c][0] += L[c] * d[0]
            vec[c][1] += L[c] * d[1]
            vec[c][2] += L[c] * d[2]
        for e, n in zip(true, normals):
            cos = n[0] * d[0] + n[1] * d[1] + n[2] * d[2]
            if cos > 0.0:
                e[0] += L[0] * cos
                e[1] += L[1] * cos
                e[2] += L[2] * cos
    sh1 = [[max(0.0, 0.25 * phi[c] + 0.5 * (vec[c][0] * n[0] + vec[c][1] * n[1] +
                                             vec[c][2] * n[2])) for c in range(3)]
           for n in normals]
    return true, sh1


def main():
    clear_scene()
    meshes = import_world(cfg["scene"])
    cam = setup_render(int(cfg["spp"]), int(cfg["bounces"]))
    dirs, omega = measure_directions(meshes)
    sun_data = bpy.data.lights.new("sun", "SUN")
    sun = bpy.data.objects.new("sun", sun_data)
    bpy.context.scene.collection.objects.link(sun)
    result = {"width": W, "height": H, "spp": cfg["spp"], "bounces": cfg["bounces"],
              "blender": bpy.app.version_string, "times": []}
    faces = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    for t in cfg["times"]:
        world_nodes("sky", t["sky_map"])
        irr = t["irradiance"]
        peak = max(irr)
        sun_data.energy = peak  # a sun lamp's strength is its irradiance (W/m^2 in Blender)
        sun_data.color = tuple(x / peak for x in irr)
        sun_data.angle = 2.0 * float(t["angular_radius"])
        import mathutils
        sun.rotation_euler = mathutils.Vector(t["direction"]).to_track_quat("Z", "Y").to_euler()
        # The sky alone, against the renderer's ambient cube (the sky pass's LUT integral):
        # checks the map's mapping, orientation and units before any probe is rendered.
        for m in meshes:
            m.hide_render = True
        sun.hide_render = True
        px, ch = render_pixels("sky-%g" % t["hour"])
        sky_cube = integrate(px, ch, dirs, omega, faces)[0]
        for m in meshes:
            m.hide_render = False
        sun.hide_render = False
        entry = {"hour": t["hour"], "sky_cube": sky_cube, "probes": []}
        for p in cfg["probes"]:
            cam.location = p["position"]
            t0 = time.time()
            record = {"id": p["id"], "position": p["position"]}
            # The sun alone (the sky black) and the sky alone (the sun off): the two terms the
            # renderer adds, each rendered with two seeds; their mean is the estimate and half
            # their difference its standard error.
            for term in ("sun", "sky"):
                if term == "sun":
                    world_nodes("black")
                elif cfg.get("sky") == "uniform":
                    world_nodes("uniform")
                else:
                    world_nodes("sky", t["sky_map"])
                sun.hide_render = term != "sun"
                runs, sh = [], []
                for seed in (1, 2):
                    bpy.context.scene.cycles.seed = seed
                    px, ch = render_pixels("probe-%s-%g-%s-%d" % (p["id"], t["hour"], term, seed))
                    true, sh1 = integrate(px, ch, dirs, omega, cfg["normals"])
                    runs.append(true)
                    sh.append(sh1)
                nb = len(runs[0])
                record[term] = [[0.5 * (runs[0][b][c] + runs[1][b][c]) for c in range(3)]
                                for b in range(nb)]
                record[term + "_noise"] = [[0.5 * abs(runs[0][b][c] - runs[1][b][c])
                                            for c in range(3)] for b in range(nb)]
                record[term + "_sh1"] = [[0.5 * (sh[0][b][c] + sh[1][b][c]) for c in range(3)]
                                         for b in range(nb)]
            sun.hide_render = False
            record["seconds"] = time.time() - t0
            entry["probes"].append(record)
            print("cycles: %g h probe %s: %.1f s" % (t["hour"], p["id"], record["seconds"]),
                  flush=True)
        result["times"].append(entry)
    with open(cfg["out"] + ".tmp", "w") as f:
        json.dump(result, f)
    os.replace(cfg["out"] + ".tmp", cfg["out"])


main()
