# utils/blender_import.py: imports a bsc-export .glb (the face mesh with its
# blendshapes as morph targets and the curves as a weights animation) into a
# new Blender scene and saves it as a .blend, ready to play:
#   - the scene's frame rate is set to --fps first (60, the curves' rate),
#     so that the importer puts the glTF's keys (in seconds) on frames;
#   - the glb is imported with smooth shading (import_shading='SMOOTH');
#   - the scene's frame_start and frame_end become the imported action's
#     frame range (the whole utterance plays, and no more).
# Run it with Blender in background mode (Debian packages blender and
# python3-numpy: Blender's glTF importer needs numpy):
#   blender -b --python-exit-code 1 --python utils/blender_import.py -- file.glb out.blend [--fps 60]
# It prints what it did; it exits 1 (with --python-exit-code 1) on an error.
import argparse
import math
import os
import sys

import bpy

USAGE = """blender -b --python-exit-code 1 --python utils/blender_import.py -- <file.glb> <out.blend> [--fps FPS]
Imports a bsc-export .glb into an empty scene at FPS frames per second
(default 60), with smooth shading, sets the scene's frame range to the
animation's and saves <out.blend>.
e.g.: blender -b --python-exit-code 1 --python utils/blender_import.py -- /tmp/utt1.glb /tmp/utt1.blend"""


def fail(message):
    print("blender_import.py: " + message, file=sys.stderr)
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(1)


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="blender_import.py", usage=USAGE, add_help=True)
    parser.add_argument("glb")
    parser.add_argument("blend")
    parser.add_argument("--fps", type=float, default=60.0)
    if len(argv) == 0:
        print("Usage: " + USAGE, file=sys.stderr)
        sys.exit(1)
    try:
        return parser.parse_args(argv)
    except SystemExit as e:  # argparse exits 2 on a usage error
        sys.exit(0 if e.code == 0 else 1)


def set_fps(scene, fps):
    # Blender's rate is fps / fps_base with an integer fps: 60 is 60 / 1,
    # 59.94 is 60 / 1.001.
    whole = int(math.ceil(fps - 1e-9))
    scene.render.fps = whole
    scene.render.fps_base = whole / fps


def main():
    args = parse_args()
    if not args.fps > 0:
        fail("--fps must be positive, got %g" % args.fps)
    glb = os.path.abspath(args.glb)
    blend = os.path.abspath(args.blend)
    if not os.path.isfile(glb):
        fail("%s not found" % args.glb)
    if not os.path.isdir(os.path.dirname(blend)):
        fail("the directory of %s does not exist" % args.blend)

    # An empty scene (no default cube, camera or light).
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    set_fps(scene, args.fps)
    try:
        result = bpy.ops.import_scene.gltf(filepath=glb, import_shading="SMOOTH")
    except Exception as e:  # the importer raises on a file it cannot read
        fail("%s: the glTF importer failed: %s" % (args.glb, e))
    if "FINISHED" not in result:
        fail("%s: the glTF importer did not finish (%s)" % (args.glb, ", ".join(result)))

    meshes = [o for o in scene.objects if o.type == "MESH"]
    if not meshes:
        fail("%s: no mesh imported" % args.glb)
    keyed = [o for o in meshes if o.data.shape_keys is not None]
    if not keyed:
        fail("%s: the mesh has no shape keys (morph targets)" % args.glb)
    obj = keyed[0]
    keys = obj.data.shape_keys
    num_shapes = len(keys.key_blocks) - 1  # less the Basis
    action = keys.animation_data.action if keys.animation_data else None
    if action is None:
        fail("%s: no shape-key animation imported" % args.glb)
    start, end = action.frame_range
    scene.frame_start = int(math.floor(start + 1e-6))
    scene.frame_end = int(math.ceil(end - 1e-6))
    scene.frame_set(scene.frame_start)
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    rate = scene.render.fps / scene.render.fps_base
    print("blender_import.py: imported %s: mesh '%s' (%d vertices) with %d shape keys, action '%s'"
          % (args.glb, obj.name, len(obj.data.vertices), num_shapes, action.name))
    print("blender_import.py: scene at %g fps (fps %d, fps_base %g), frames %d to %d (%.3f s); saved %s"
          % (rate, scene.render.fps, scene.render.fps_base, scene.frame_start, scene.frame_end,
             (scene.frame_end - scene.frame_start) / rate, args.blend))


main()
