# adsx Blender driver (exporters/blender). Runs inside Blender 3.4+:
#   blender -b --factory-startup -noaudio --python-exit-code 1 -P script.py -- [--manifest jobs.json]
# Every value comes from data: a JSON manifest named on the command line, or the JOBS
# literal the C++ writer appends to a self-contained script. No scene text is ever
# turned into code. All coordinates are already in the camera-aligned Blender frame
# (blender.h, BlenderFrame: the camera at (0, 0, d) with the identity rotation, which
# Blender's float Euler angles store exactly); colours are linear RGB.
# Each job writes its multilayer EXR and then a status file whose first line is "ok" or
# "error" (the rest: the message), so one failing scene never stops the others, and the
# runner can tell which job a hard crash interrupted (the first one without a status).

import json
import math
import sys
import traceback

AOV_NAMES = ("adsx_ambient", "adsx_diffuse", "adsx_specular")
NORMAL_ATTRIBUTE = "adsx_normal"


def write_status(path, ok, message=""):
    with open(path, "w", encoding="utf-8") as f:
        f.write(("ok" if ok else "error") + "\n" + message)


class NodeGraph:
    """Small helper over a node tree: an argument is either an output socket or a
    constant (float or 3-tuple) put into the input's default_value."""

    def __init__(self, tree):
        self.nodes = tree.nodes
        self.links = tree.links

    def _feed(self, socket, value):
        if isinstance(value, (int, float)):
            socket.default_value = float(value)
        elif isinstance(value, (list, tuple)):
            value = tuple(float(x) for x in value)
            if len(socket.default_value) == 4:  # colour sockets are RGBA
                value = value + (1.0,)
            socket.default_value = value
        elif value is None:
            raise ValueError("adsx driver: no value for input " + socket.name)
        else:
            self.links.new(value, socket)

    def vec(self, op, a, b=None, scale=None):
        node = self.nodes.new("ShaderNodeVectorMath")
        node.operation = op
        self._feed(node.inputs[0], a)
        if b is not None:
            self._feed(node.inputs[1], b)
        if scale is not None:
            self._feed(node.inputs["Scale"], scale)
        if op in ("DOT_PRODUCT", "LENGTH", "DISTANCE"):
            return node.outputs["Value"]
        return node.outputs["Vector"]

    def math(self, op, a, b=None, c=None):
        node = self.nodes.new("ShaderNodeMath")
        node.operation = op
        node.use_clamp = False
        self._feed(node.inputs[0], a)
        if b is not None:
            self._feed(node.inputs[1], b)
        if c is not None:
            self._feed(node.inputs[2], c)
        return node.outputs[0]

    def product(self, factors):
        """Product of scalar sockets/constants; None factors stand for 1 and are
        skipped (an unlinked input would silently read its default 0.5); None for an
        empty product."""
        result = None
        for f in factors:
            if f is None:
                continue
            result = f if result is None else self.math("MULTIPLY", result, f)
        return result

    def scaled(self, colour, factor):
        return colour if factor is None else self.vec("SCALE", colour, scale=factor)

    def total(self, terms):
        result = None
        for t in terms:
            result = t if result is None else self.vec("ADD", result, t)
        return (0.0, 0.0, 0.0) if result is None else result


def power_or_one(g, base, exponent):
    # c^0 = 1 for every c, 0^0 included (docs/model.md); no POWER node is built for it,
    # so the answer does not depend on Blender's pow. POWER returns 0 for a negative base
    # with a fractional exponent, so the base is clamped to >= 0 first.
    if exponent == 0:
        return None
    return g.math("POWER", g.math("MAXIMUM", base, 0.0), exponent)


# Below this x = 1 - c, ln(1 - x) comes from its series: the first five terms leave
# x^6/6 < 2e-13 out, far below float rounding even when multiplied by n = 1e4.
SERIES_BELOW = 0.01


def highlight_power(g, a, b, c, exponent):
    """c^n for c = a.b of two unit vectors, accurate where it matters for large n.
    POWER(c, n) in float is off by n times the rounding of c (~1e-7): 5e-4 of the peak
    at n = 5000. Here 1 - c = |a - b|^2 / 2, whose error is relative (the vectors' length
    errors scale with a - b), and c^n = exp(n ln(1 - x)) with ln from its series for
    small x. Zero where c <= 0 (as max(c, 0)^n)."""
    if exponent == 0:
        return None
    d = g.vec("SUBTRACT", a, b)
    x = g.math("MULTIPLY", 0.5, g.vec("DOT_PRODUCT", d, d))
    # -ln(1 - x) = x (1 + x (1/2 + x (1/3 + x (1/4 + x / 5))))
    inner = g.math("MULTIPLY_ADD", x, 0.2, 0.25)
    for coefficient in (1.0 / 3.0, 0.5, 1.0):
        inner = g.math("MULTIPLY_ADD", x, inner, coefficient)
    series = g.math("MULTIPLY", -1.0, g.math("MULTIPLY", x, inner))
    logarithm = g.math("LOGARITHM", g.math("SUBTRACT", 1.0, x), math.e)
    small = g.math("LESS_THAN", x, SERIES_BELOW)
    ln_c = g.math("MULTIPLY_ADD", small, g.math("SUBTRACT", series, logarithm), logarithm)
    power = g.math("EXPONENT", g.math("MULTIPLY", exponent, ln_c))
    return g.math("MULTIPLY", power, g.math("GREATER_THAN", c, 0.0))


def light_factor(g, light, position):
    """Builds L (unit, to the light) and f = attenuation * spot (None when 1)."""
    if light["type"] == "directional":
        return tuple(light["to_light"]), None
    to_light = g.vec("SUBTRACT", tuple(light["position"]), position)
    factors = []
    L = g.vec("NORMALIZE", to_light)
    att = light.get("attenuation")
    if att is not None:
        kc, kl, kq = att
        d = g.vec("LENGTH", to_light)
        denominator = g.math("ADD", g.math("ADD", kc, g.math("MULTIPLY", kl, d)),
                             g.math("MULTIPLY", kq, g.math("MULTIPLY", d, d)))
        factors.append(g.math("DIVIDE", 1.0, denominator))
    spot = light.get("spot")
    if spot is not None:
        cos_theta = g.vec("DOT_PRODUCT", L, tuple(spot["minus_axis"]))
        inside = g.math("SUBTRACT", 1.0, g.math("LESS_THAN", cos_theta, spot["cos_cutoff"]))
        factors.append(inside)
        p = power_or_one(g, cos_theta, spot["exponent"])
        if p is not None:
            factors.append(p)
    return L, g.product(factors)


def build_ads_material(job, material):
    mat = bpy.data.materials.new(material["blender_name"])
    mat.use_nodes = True
    tree = mat.node_tree
    tree.nodes.clear()
    g = NodeGraph(tree)
    geometry = tree.nodes.new("ShaderNodeNewGeometry")
    P = geometry.outputs["Position"]
    V = geometry.outputs["Incoming"]  # unit, surface point -> camera
    attribute = tree.nodes.new("ShaderNodeAttribute")
    attribute.attribute_type = "GEOMETRY"
    attribute.attribute_name = NORMAL_ATTRIBUTE
    n_raw = g.vec("NORMALIZE", attribute.outputs["Vector"])
    # The model's normal faces the viewer: flipped when N.V < 0 (docs/model.md).
    flip = g.math("SUBTRACT", 1.0,
                  g.math("MULTIPLY", 2.0, g.math("LESS_THAN", g.vec("DOT_PRODUCT", n_raw, V), 0.0)))
    if job.get("fault") == "no_normal_flip":
        flip = None
    N = g.scaled(n_raw, flip)
    terms = job["terms"]
    diffuse, specular = [], []
    for light, products in zip(job["lights"], material["light_products"]):
        L, f = light_factor(g, light, P)
        n_dot_l = g.vec("DOT_PRODUCT", N, L)
        gate = g.math("GREATER_THAN", n_dot_l, 0.0)  # N.L > 0, else no contribution
        if terms["diffuse"]:
            diffuse.append(g.scaled(tuple(products["diffuse"]), g.product([f, gate, n_dot_l])))
        if terms["specular"]:
            if job["specular_model"] == "phong":
                a = g.vec("REFLECT", g.vec("SCALE", L, scale=-1.0), N)  # R = 2(N.L)N - L
                b = V
            else:
                a = N
                b = g.vec("NORMALIZE", g.vec("ADD", L, V))  # H; zero vector when L+V = 0
            c = g.vec("DOT_PRODUCT", a, b)
            if job.get("fault") == "plain_power":
                p = power_or_one(g, c, material["shininess"])
            else:
                p = highlight_power(g, a, b, c, material["shininess"])
            specular.append(g.scaled(tuple(products["specular"]), g.product([f, gate, p])))
    ambient = tuple(material["ambient_term"]) if terms["ambient"] else (0.0, 0.0, 0.0)
    values = (ambient, g.total(diffuse), g.total(specular))
    for name, value in zip(AOV_NAMES, values):
        aov = tree.nodes.new("ShaderNodeOutputAOV")
        if hasattr(aov, "aov_name"):  # Blender 4.x
            aov.aov_name = name
        else:  # Blender 3.4: .name is the AOV name
            aov.name = name
        g._feed(aov.inputs["Color"], value)
    emission = tree.nodes.new("ShaderNodeEmission")
    g._feed(emission.inputs["Color"], g.total(list(values)))
    emission.inputs["Strength"].default_value = 1.0
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    tree.links.new(emission.outputs["Emission"], output.inputs["Surface"])
    return mat


def build_mesh(job, obj_data, material):
    mesh = bpy.data.meshes.new(obj_data["blender_name"])
    v = obj_data["vertices"]
    t = obj_data["triangles"]
    vertices = [(v[i], v[i + 1], v[i + 2]) for i in range(0, len(v), 3)]
    triangles = [(t[i], t[i + 1], t[i + 2]) for i in range(0, len(t), 3)]
    mesh.from_pydata(vertices, [], triangles)
    mesh.polygons.foreach_set("use_smooth", [True] * len(mesh.polygons))
    normals = mesh.attributes.new(NORMAL_ATTRIBUTE, "FLOAT_VECTOR", "POINT")
    normals.data.foreach_set("vector", obj_data["normals"])
    mesh.update()
    mesh.materials.append(material)
    ob = bpy.data.objects.new(obj_data["blender_name"], mesh)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def build_camera(job):
    cam_job = job["camera"]
    data = bpy.data.cameras.new("adsx_camera")
    data.type = "PERSP"
    data.sensor_fit = cam_job["sensor_fit"]
    if data.sensor_fit == "HORIZONTAL":
        data.angle_x = cam_job["fov"]
    else:
        data.angle_y = cam_job["fov"]
    data.shift_x = data.shift_y = 0.0
    data.clip_start = cam_job["clip_start"]
    data.clip_end = cam_job["clip_end"]
    ob = bpy.data.objects.new("adsx_camera", data)
    bpy.context.scene.collection.objects.link(ob)
    m = cam_job["matrix_world"]  # row-major 4x4, camera-to-world in Blender axes
    ob.matrix_world = mathutils.Matrix([m[0:4], m[4:8], m[8:12], m[12:16]])
    bpy.context.scene.camera = ob


def configure_render(job):
    scene = bpy.context.scene
    settings = job["render"]
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = settings["samples"]
    scene.cycles.use_adaptive_sampling = settings["adaptive_sampling"]
    scene.cycles.use_denoising = settings["denoising"]
    scene.cycles.pixel_filter_type = settings["filter"]
    scene.cycles.filter_width = settings["filter_width"]
    scene.cycles.max_bounces = 0
    scene.cycles.light_sampling_threshold = 0.0
    scene.cycles.sample_offset = 0
    scene.cycles.seed = 0
    scene.cycles.use_animated_seed = False
    scene.cycles.film_exposure = 1.0
    scene.render.film_transparent = True
    scene.render.resolution_x = job["width"]
    scene.render.resolution_y = job["height"]
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1.0
    scene.render.use_border = False
    scene.render.threads_mode = "FIXED"
    scene.render.threads = settings["threads"]
    view = scene.view_settings
    view.view_transform = "Standard"
    view.look = "None"
    view.exposure = 0.0
    view.gamma = 1.0
    image = scene.render.image_settings
    image.file_format = "OPEN_EXR_MULTILAYER"
    image.color_depth = "32"
    image.exr_codec = "NONE"  # ZIP costs ~0.2 s per image; the normaliser rewrites it anyway
    scene.render.use_file_extension = False
    scene.render.filepath = job["output"]
    layer = scene.view_layers[0]
    for name in AOV_NAMES:
        aov = layer.aovs.add()
        aov.name = name
        aov.type = "COLOR"


def reset_blend_data():
    bpy.ops.wm.read_factory_settings(use_empty=True)  # no objects, no world


def run_job(job):
    fault = job.get("fault", "")
    if fault == "python_error":
        raise RuntimeError("fault injected: python_error")
    if fault == "crash_process":
        import os
        import signal
        os.kill(os.getpid(), signal.SIGKILL)
    reset_blend_data()
    scene = bpy.context.scene
    scene.world = bpy.data.worlds.new("adsx_world")  # black background, no light
    scene.world.use_nodes = False
    scene.world.color = (0.0, 0.0, 0.0)
    configure_render(job)
    build_camera(job)
    if job["mode"] == "shader":
        materials = [build_ads_material(job, m) for m in job["materials"]]
        for obj_data in job["objects"]:
            build_mesh(job, obj_data, materials[obj_data["material"]])
    else:
        build_physical(job)
    bpy.ops.render.render(write_still=True)


def build_physical(job):
    """Physical mode: Diffuse BSDF (+ Glossy Ashikhmin-Shirley) under Blender lamps."""
    scene = bpy.context.scene
    layer = scene.view_layers[0]
    for attr in ("use_pass_diffuse_direct", "use_pass_diffuse_color",
                 "use_pass_glossy_direct", "use_pass_glossy_color"):
        setattr(layer, attr, True)
    materials = []
    for m in job["materials"]:
        mat = bpy.data.materials.new(m["blender_name"])
        mat.use_nodes = True
        tree = mat.node_tree
        tree.nodes.clear()
        diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
        diffuse.inputs["Color"].default_value = tuple(m["kd"]) + (1.0,)
        diffuse.inputs["Roughness"].default_value = 0.0
        shader = diffuse.outputs["BSDF"]
        if m.get("glossy_roughness") is not None:
            glossy = tree.nodes.new("ShaderNodeBsdfGlossy")
            glossy.distribution = "ASHIKHMIN_SHIRLEY"
            glossy.inputs["Color"].default_value = tuple(m["ks"]) + (1.0,)
            glossy.inputs["Roughness"].default_value = m["glossy_roughness"]
            add = tree.nodes.new("ShaderNodeAddShader")
            tree.links.new(shader, add.inputs[0])
            tree.links.new(glossy.outputs["BSDF"], add.inputs[1])
            shader = add.outputs["Shader"]
        output = tree.nodes.new("ShaderNodeOutputMaterial")
        tree.links.new(shader, output.inputs["Surface"])
        materials.append(mat)
    for obj_data in job["objects"]:
        ob = build_mesh(job, obj_data, materials[obj_data["material"]])
        mesh = ob.data
        # Exact smooth normals for the BSDF: custom split normals (the attribute route is
        # for shader nodes only).
        if hasattr(mesh, "use_auto_smooth"):
            mesh.use_auto_smooth = True
            mesh.auto_smooth_angle = math.pi
        n = obj_data["normals"]
        mesh.normals_split_custom_set_from_vertices(
            [(n[i], n[i + 1], n[i + 2]) for i in range(0, len(n), 3)])
    for index, lamp in enumerate(job["lamps"]):
        build_lamp(index, lamp)


def build_lamp(index, lamp):
    if lamp["type"] == "directional":
        data = bpy.data.lights.new("adsx_lamp%d" % index, "SUN")
        data.angle = 0.0
        data.energy = math.pi  # irradiance pi: a Diffuse BSDF of colour kd returns kd cos
    else:
        data = bpy.data.lights.new("adsx_lamp%d" % index, "POINT")
        data.shadow_soft_size = 0.0
        data.energy = 4.0 * math.pi * math.pi  # intensity pi W/sr
        data.use_nodes = True
        tree = data.node_tree
        g = NodeGraph(tree)
        emission = next(n for n in tree.nodes if n.type == "EMISSION")
        falloff = tree.nodes.new("ShaderNodeLightFalloff")
        falloff.inputs["Strength"].default_value = 1.0
        falloff.inputs["Smooth"].default_value = 0.0
        strength = falloff.outputs["Constant"]  # no 1/d^2: the model's attenuation instead
        factors = [strength]
        att = lamp.get("attenuation")
        if att is not None:
            kc, kl, kq = att
            path = tree.nodes.new("ShaderNodeLightPath")
            d = path.outputs["Ray Length"]
            denominator = g.math("ADD", g.math("ADD", kc, g.math("MULTIPLY", kl, d)),
                                 g.math("MULTIPLY", kq, g.math("MULTIPLY", d, d)))
            factors.append(g.math("DIVIDE", 1.0, denominator))
        spot = lamp.get("spot")
        if spot is not None:
            geometry = tree.nodes.new("ShaderNodeNewGeometry")
            # In a lamp's tree Normal is the unit direction light -> shaded point.
            cos_theta = g.vec("DOT_PRODUCT", geometry.outputs["Normal"], tuple(spot["axis"]))
            factors.append(g.math("SUBTRACT", 1.0,
                                  g.math("LESS_THAN", cos_theta, spot["cos_cutoff"])))
            p = power_or_one(g, cos_theta, spot["exponent"])
            if p is not None:
                factors.append(p)
        tree.links.new(g.product(factors), emission.inputs["Strength"])
    data.color = tuple(lamp["colour"])
    data.cycles.cast_shadow = lamp["cast_shadow"]
    ob = bpy.data.objects.new("adsx_lamp%d" % index, data)
    m = lamp["matrix_world"]
    ob.matrix_world = mathutils.Matrix([m[0:4], m[4:8], m[8:12], m[12:16]])
    bpy.context.scene.collection.objects.link(ob)


def load_jobs(argv, embedded):
    args = argv[argv.index("--") + 1:] if "--" in argv else []
    if "--manifest" in args:
        with open(args[args.index("--manifest") + 1], encoding="utf-8") as f:
            return json.load(f)["jobs"]
    if embedded is None:
        raise SystemExit("adsx driver: no --manifest and no embedded jobs")
    return embedded


def main(embedded=None):
    global bpy, mathutils
    import bpy
    import mathutils
    print("adsx: blender", bpy.app.version_string, flush=True)
    for job in load_jobs(sys.argv, embedded):
        try:
            run_job(job)
            write_status(job["status"], True)
        except Exception:
            write_status(job["status"], False, traceback.format_exc())
        print("adsx: job done:", job["status"], flush=True)
    keep_bytecode()


def keep_bytecode():
    """Blender compiles its Python modules at every start and writes no bytecode. When
    adsx names a cache (PYTHONPYCACHEPREFIX, exporters/blender/runner.h), every module
    this run loaded from a source newer than its bytecode there is compiled into it, for
    the next start. A cache is only a cache: nothing here fails a run."""
    if not sys.pycache_prefix:
        return
    import importlib.util
    import os
    import py_compile
    for module in list(sys.modules.values()):
        source = getattr(module, "__file__", None)
        if not isinstance(source, str) or not source.endswith(".py"):
            continue
        try:
            cached = importlib.util.cache_from_source(source)
            if not os.path.exists(cached) or os.path.getmtime(cached) < os.path.getmtime(source):
                py_compile.compile(source, cfile=cached, doraise=True)
        except Exception:
            pass
