#!/usr/bin/env python3
"""The layering rule of stride (docs/architecture.md), checked over the sources and the build.

1. Includes: a file under src/<layer>/ may include stride headers only from the layers that
   layer may depend on (the table below, the same as docs/architecture.md's).
2. Links: in the CMake target graph, no library below the back-ends (core .. runtime, registry,
   builtin's inputs excepted) reaches MuJoCo, OpenGL/EGL/GLFW or Fast-DDS, however indirectly.

The link check configures a throwaway build tree (tests off) to read CMake's target graph, so
it never touches a build in progress.

usage: check_layers.py <source dir> [--links]   (exit 1 and one line per violation)
"""
import os
import re
import subprocess
import sys
import tempfile

# layer -> the layers its sources may include (itself always allowed). "control/servo" and the
# protocol are freestanding (shared with the firmware): they include nothing but themselves.
ALLOWED = {
    "core": set(),
    "config": set(),
    "protocol": {"core"},  # host_convert.hpp only converts to core's structs
    "control/servo": set(),
    # The host's sensor processing (pitch filter, boom speed, debouncer) and its fault checks: plain
    # C++ on core's vocabulary only, so that both back-ends can run it.
    "sensing": {"core"},
    "msg": {"core"},
    "model": {"core", "config"},
    "registry": {"core", "config", "model"},
    "control": {"core", "config", "model", "registry"},
    # controller.type python: the registry entry and the interpreter plug-in it loads.
    "pyctl": {"core", "config", "model", "registry"},
    # Deployed policies: the observation layout, the MLP, controller.type hlip_policy.
    "policy": {"core", "config", "model", "registry", "control"},
    "log": {"core", "msg"},
    "runtime": {"core", "config", "model", "msg", "log"},
    # The back-ends: siblings that know core, the descriptions, the servo and the host's sensor
    # processing, never each other.
    "sim": {"core", "config", "model", "registry", "protocol", "control/servo", "sensing"},
    "hw": {"core", "config", "model", "registry", "protocol", "control/servo", "sensing"},
    "bus": {"core", "config", "msg"},
    "render": {"core", "config", "model", "sim"},
    # Above the runtime: the composition root and the tools built on it.
    "builtin": {"core", "config", "model", "registry", "runtime", "control", "controllers", "pyctl",
                "policy", "sim", "hw"},
    "sweep": {"core", "config", "runtime", "builtin"},
    # The benchmark: conditions expanded into sweep cells, their summaries scored.
    "evaluate": {"core", "config", "runtime", "builtin", "sweep"},
    # The learning environment's core: a run built by builtin, the H-LIP's residual hook, the
    # benchmark's model ranges for domain randomization.
    "learn": {"core", "config", "model", "registry", "runtime", "builtin", "control", "policy",
              "evaluate"},
    "bench": {"core", "config", "model", "msg", "log", "runtime", "builtin", "sim"},
    "web": {"core", "config", "model", "runtime", "sim"},
    "app": None,  # the command-line tool may use everything
}
# examples/ (controllers/...) register into the registry like control/ does.
EXAMPLES_ALLOWED = {"core", "config", "model", "registry", "control"}

# Libraries that must never reach the heavy dependencies.
LIGHT_TARGETS = ["stride_core", "stride_config", "stride_model", "stride_registry", "stride_msg",
                 "stride_log", "stride_runtime", "stride_control", "stride_control_s2s",
                 "stride_servo", "stride_protocol", "stride_sensing"]
HEAVY = re.compile(r"mujoco|OpenGL|EGL|glfw|fastrtps|fastcdr|fastdds", re.IGNORECASE)

INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/([^"]*)"', re.M)


def layer_of(rel):
    parts = rel.split(os.sep)
    if parts[0] == "control" and len(parts) > 1 and parts[1] == "servo":
        return "control/servo"
    return parts[0]


def included_layer(top, rest):
    if top == "control" and rest.startswith("servo/"):
        return "control/servo"
    return top


def check_includes(src_root, problems):
    src = os.path.join(src_root, "src")
    for dirpath, _, files in os.walk(src):
        for f in files:
            if not f.endswith((".hpp", ".cpp", ".h")):
                continue
            path = os.path.join(dirpath, f)
            rel = os.path.relpath(path, src)
            layer = layer_of(rel)
            if layer not in ALLOWED:
                problems.append(f"src/{rel}: layer '{layer}' is not in the layer table")
                continue
            allowed = ALLOWED[layer]
            if allowed is None:
                continue
            with open(path, encoding="utf-8") as fh:
                text = fh.read()
            for top, rest in INCLUDE.findall(text):
                dep = included_layer(top, rest)
                if dep == layer or (layer == "control" and dep == "control/servo"):
                    continue
                if dep in ALLOWED or dep == "controllers":
                    if dep not in allowed:
                        problems.append(f"src/{rel}: includes {top}/{rest}, but {layer} may not "
                                        f"depend on {dep}")
    examples = os.path.join(src_root, "examples")
    for dirpath, _, files in os.walk(examples):
        for f in files:
            if not f.endswith((".hpp", ".cpp")):
                continue
            path = os.path.join(dirpath, f)
            with open(path, encoding="utf-8") as fh:
                for top, rest in INCLUDE.findall(fh.read()):
                    dep = included_layer(top, rest)
                    if dep in ALLOWED and dep not in EXAMPLES_ALLOWED and dep != "control/servo":
                        problems.append(f"{os.path.relpath(path, src_root)}: includes {top}/{rest}, "
                                        f"but examples may not depend on {dep}")


def check_links(src_root, problems):
    with tempfile.TemporaryDirectory() as tmp:
        dot = os.path.join(tmp, "targets.dot")
        r = subprocess.run(["cmake", "-S", src_root, "-B", os.path.join(tmp, "build"), "-G", "Ninja",
                            "-DSTRIDE_BUILD_TESTS=OFF", f"--graphviz={dot}"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if r.returncode != 0:
            problems.append("cmake could not configure the sources: " + r.stdout[-500:])
            return
        with open(dot, encoding="utf-8") as fh:
            text = fh.read()
    names = dict(re.findall(r'"(node\d+)"\s*\[\s*label\s*=\s*"([^"]+)"', text))
    edges = {}
    for a, b in re.findall(r'"(node\d+)"\s*->\s*"(node\d+)"', text):
        edges.setdefault(a, set()).add(b)
    by_name = {v: k for k, v in names.items()}
    for target in LIGHT_TARGETS:
        if target not in by_name:
            problems.append(f"target {target} not found in the build's target graph")
            continue
        seen, stack, path_to = set(), [by_name[target]], {by_name[target]: [target]}
        while stack:
            node = stack.pop()
            for nxt in edges.get(node, ()):
                if nxt in seen:
                    continue
                seen.add(nxt)
                path_to[nxt] = path_to[node] + [names.get(nxt, nxt)]
                if HEAVY.search(names.get(nxt, "")):
                    problems.append(f"{target} links {names[nxt]}: " + " -> ".join(path_to[nxt]))
                    continue
                stack.append(nxt)


def main():
    if len(sys.argv) not in (2, 3) or (len(sys.argv) == 3 and sys.argv[2] != "--links"):
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    problems = []
    check_includes(sys.argv[1], problems)
    if len(sys.argv) == 3:
        check_links(os.path.abspath(sys.argv[1]), problems)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} layering violation(s) (the rule: docs/architecture.md)")
        return 1
    print("layers: every include and link follows docs/architecture.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
