#!/usr/bin/python3
"""Export a MAPPO actor to formbench's policy format (safetensors, SPEC §5).

Usage:
  tools/export_policy.py CHECKPOINT --n-agents N --out FILE.safetensors
                         [--activation relu|tanh] [--u-range U] [--obs-layout LAYOUT.json]
                         [--diff-drive 'vmas>=1.4.2'|'vmas<=1.4.1']

CHECKPOINT is either a BenchMARL checkpoint (a dict whose "loss_agents" state dict holds
"actor_network_params.module.0.module.0.mlp.params.{0,2,4,...}.{weight,bias}") or a torch.save'd
state_dict of an nn.Sequential of Linear layers with activations between them (keys
"0.weight", "0.bias", "2.weight", ...). The safetensors file is written with plain json/struct
(no safetensors package), so Debian's python3-torch is all it needs. Errors print one line and
exit with code 2.
"""
import argparse
import json
import os
import re
import struct
import sys

BENCHMARL_PREFIX = "actor_network_params.module.0.module.0.mlp.params."

# SPEC §5's observation layout, the same as formbench's ObservationLayout::paper().
PAPER_LAYOUT = {"fields": [
    {"field": "self_pos", "frame": "world"},
    {"field": "self_vel", "frame": "local"},
    {"field": "self_load"},
    {"field": "others", "frame": "local", "items": ["dpos", "load"]},
    {"field": "lidar", "rays": 12, "range": 0.35},
    {"field": "footprint_rays", "rays": 12, "range": 1.4},
    {"field": "s_load"},
]}

# VMAS's constants as formbench's PhysicsSettings records them.
VMAS_PHYSICS = {"dt": 0.1, "substeps": 1, "drag": 0.25, "collision_force": 100.0,
                "contact_margin": 1e-3, "line_min_dist": 4 / 6e2, "min_dist": 1e-6,
                "agent_mass": 1.0, "u_range": 1.0, "arena_half_size": 1.0, "rk4": True,
                "diff_drive": "vmas>=1.4.2", "broad_phase_skip": False}
DIFF_DRIVES = ("vmas>=1.4.2", "vmas<=1.4.1")

ITEM_SIZE = {"dpos": 2, "load": 1, "dvel": 2, "dist": 1}
FIELD_SIZE = {"self_pos": 2, "self_vel": 2, "self_load": 1, "self_heading": 1,
              "self_heading_vec": 2, "self_ang_vel": 1, "self_inside": 1, "com_rel": 2,
              "s_load": 1}


class ExportError(Exception):
    pass


def layout_dimension(layout, n):
    d = 0
    for f in layout["fields"]:
        name = f.get("field")
        if name == "others":
            d += sum(ITEM_SIZE[i] for i in f["items"]) * (n - 1)
        elif name in ("lidar", "footprint_rays"):
            d += int(f.get("rays", 12))
        elif name in FIELD_SIZE:
            d += FIELD_SIZE[name]
        else:
            raise ExportError("observation layout: unknown field %r" % name)
    return d


def find_layers(state, source):
    """Returns [(weight, bias), ...] in layer order from a BenchMARL or nn.Sequential state dict."""
    pattern = None
    if any(k.startswith(BENCHMARL_PREFIX) for k in state):
        pattern = re.compile(re.escape(BENCHMARL_PREFIX) + r"(\d+)\.(weight|bias)$")
    elif any(re.match(r"^\d+\.(weight|bias)$", k) for k in state):
        pattern = re.compile(r"^(\d+)\.(weight|bias)$")
    else:
        raise ExportError("%s: no actor parameters found (expected keys %s{0,2,4,6}.weight or an "
                          "nn.Sequential state_dict with 0.weight, 0.bias, ...)"
                          % (source, BENCHMARL_PREFIX))
    found = {}
    for k, v in state.items():
        m = pattern.match(k)
        if m:
            found.setdefault(int(m.group(1)), {})[m.group(2)] = v
    layers = []
    for idx in sorted(found):
        entry = found[idx]
        if "weight" not in entry or "bias" not in entry:
            raise ExportError("%s: layer %d lacks its %s" % (source, idx,
                              "bias" if "weight" in entry else "weight"))
        w, b = entry["weight"].detach().to("cpu"), entry["bias"].detach().to("cpu")
        # BenchMARL's shared-parameter MultiAgentMLP stacks one copy: [1, out, in] and [1, out].
        if w.dim() == 3:
            if w.shape[0] != 1:
                raise ExportError("%s: layer %d has %d agent copies (share_params=False); formbench "
                                  "runs one shared actor" % (source, idx, w.shape[0]))
            w = w[0]
        if b.dim() == 2:
            if b.shape[0] != 1:
                raise ExportError("%s: layer %d bias has %d agent copies" % (source, idx, b.shape[0]))
            b = b[0]
        if w.dim() != 2 or b.dim() != 1 or b.shape[0] != w.shape[0]:
            raise ExportError("%s: layer %d has weight %s and bias %s, not [out, in] and [out]"
                              % (source, idx, list(w.shape), list(b.shape)))
        layers.append((w.float().contiguous(), b.float().contiguous()))
    for k in range(1, len(layers)):
        if layers[k][0].shape[1] != layers[k - 1][0].shape[0]:
            raise ExportError("%s: layer %d takes %d inputs but the previous layer gives %d"
                              % (source, k, layers[k][0].shape[1], layers[k - 1][0].shape[0]))
    return layers


def load_state(path):
    import torch
    try:
        ckpt = torch.load(path, map_location="cpu")
    except Exception as e:  # torch raises many types for unreadable files
        raise ExportError("%s: cannot load checkpoint (%s)" % (path, str(e).splitlines()[0] if str(e) else type(e).__name__))
    if isinstance(ckpt, dict) and "loss_agents" in ckpt:
        state = ckpt["loss_agents"]
    elif isinstance(ckpt, dict) and "state_dict" in ckpt and isinstance(ckpt["state_dict"], dict):
        state = ckpt["state_dict"]
    else:
        state = ckpt
    if hasattr(state, "state_dict") and not isinstance(state, dict):
        state = state.state_dict()
    if not isinstance(state, dict):
        raise ExportError("%s: checkpoint is not a state dict" % path)
    return state


def tensor_bytes(t):
    # Little-endian float32, row-major.
    flat = t.reshape(-1).tolist()
    return struct.pack("<%df" % len(flat), *flat)


def write_safetensors(path, tensors, metadata):
    header, blobs, offset = {}, [], 0
    for name in sorted(tensors):
        t = tensors[name]
        data = tensor_bytes(t)
        header[name] = {"dtype": "F32", "shape": list(t.shape), "data_offsets": [offset, offset + len(data)]}
        blobs.append(data)
        offset += len(data)
    header["__metadata__"] = metadata
    h = json.dumps(header, separators=(",", ":")).encode("utf-8")
    h += b" " * ((8 - len(h) % 8) % 8)
    tmp = path + ".tmp.%d" % os.getpid()
    try:
        with open(tmp, "wb") as f:
            f.write(struct.pack("<Q", len(h)))
            f.write(h)
            for b in blobs:
                f.write(b)
        os.replace(tmp, path)
    except OSError as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise ExportError("%s: cannot write (%s)" % (path, e.strerror))


def vmas_physics_note(diff_drive):
    """The metadata's statement of the VMAS physics assumed (formbench's policy_file.cc writes the
    same)."""
    if diff_drive == "vmas<=1.4.1":
        return "VMAS <= 1.4.1 (DiffDrive F = m*delta/dt, no velocity feedback)"
    return "VMAS >= 1.4.2 (1.4.2, 1.4.3, 1.5.2: DiffDrive F = m*(delta - v*dt)/dt^2)"


def export(checkpoint, n_agents, out, activation="relu", u_range=1.0, layout=None,
           diff_drive="vmas>=1.4.2"):
    if n_agents < 1:
        raise ExportError("--n-agents must be at least 1")
    if not (u_range > 0):
        raise ExportError("--u-range must be positive")
    layout = layout or PAPER_LAYOUT
    layers = find_layers(load_state(checkpoint), checkpoint)
    dim = layout_dimension(layout, n_agents)
    if layers[0][0].shape[1] != dim:
        raise ExportError("%s: the actor takes %d inputs but the observation layout gives %d for "
                          "N = %d (3N + 27 for the paper's layout); check --n-agents or pass "
                          "--obs-layout" % (checkpoint, layers[0][0].shape[1], dim, n_agents))
    if layers[-1][0].shape[0] != 4:
        raise ExportError("%s: the actor's last layer has %d outputs, not 4 (loc and scale of "
                          "(v, omega))" % (checkpoint, layers[-1][0].shape[0]))
    tensors = {}
    for k, (w, b) in enumerate(layers):
        tensors["layers.%d.weight" % k] = w
        tensors["layers.%d.bias" % k] = b
    physics = dict(VMAS_PHYSICS)
    physics["u_range"] = float(u_range)
    if diff_drive not in DIFF_DRIVES:
        raise ExportError("--diff-drive must be one of %s" % ", ".join(DIFF_DRIVES))
    physics["diff_drive"] = diff_drive
    metadata = {
        "format": "formbench-policy/1",
        "n_agents": str(n_agents),
        "activation": activation,
        "u_range": repr(float(u_range)),
        "hidden_sizes": json.dumps([int(w.shape[0]) for w, _ in layers[:-1]]),
        "obs_layout": json.dumps(layout),
        "physics": json.dumps(physics),
        "vmas_physics": vmas_physics_note(diff_drive),
        "source": os.path.basename(checkpoint),
    }
    write_safetensors(out, tensors, metadata)
    return layers


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("checkpoint")
    p.add_argument("--n-agents", type=int, required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--activation", choices=["relu", "tanh"], default="relu")
    p.add_argument("--u-range", type=float, default=1.0)
    p.add_argument("--obs-layout", help="JSON file with a formbench observation layout")
    p.add_argument("--diff-drive", choices=DIFF_DRIVES, default="vmas>=1.4.2",
                   help="the VMAS version's DiffDrive the actor was trained with")
    a = p.parse_args(argv)
    try:
        layout = None
        if a.obs_layout:
            try:
                with open(a.obs_layout) as f:
                    layout = json.load(f)
            except (OSError, ValueError) as e:
                raise ExportError("%s: cannot read layout (%s)" % (a.obs_layout, e))
        layers = export(a.checkpoint, a.n_agents, a.out, a.activation, a.u_range, layout,
                        a.diff_drive)
    except ExportError as e:
        print("export_policy: error: %s" % e, file=sys.stderr)
        return 2
    except ImportError:
        print("export_policy: error: PyTorch is not importable (use /usr/bin/python3 with Debian's "
              "python3-torch)", file=sys.stderr)
        return 2
    shapes = " -> ".join(str(int(w.shape[1])) for w, _ in layers) + " -> %d" % int(layers[-1][0].shape[0])
    print("wrote %s: %s %s, N = %d" % (a.out, shapes, a.activation, a.n_agents), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
