#!/usr/bin/env python3
"""Every absolute system path that lipkit's scripts, sources and tests use
(/usr/..., /etc/..., /opt/..., /var/...) must be installed by a package that
`make deps` installs: one listed in utils/packages.txt, one of their
dependencies, or an Essential package.  A path that only exists because of an
earlier hand install fails here, not on a new user's machine.

  check_system_paths.py ROOT      prints one line per path, exits 1 on any bad one
"""
import os
import re
import subprocess
import sys

PATH_RE = re.compile(r"(?<![A-Za-z0-9_.~$-])/(?:usr|etc|opt|var)/[A-Za-z0-9_./+@-]*")
# Not system paths: a program name given to the option parser in a unit test.
SKIP_FILES = re.compile(r"(^tests/data/|-test\.cc$|^tests/system-paths/)")


def tracked_files(root):
    out = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True)
    if out.returncode == 0:
        files = out.stdout.decode().split("\0")
    else:  # not a git checkout (an unpacked tarball): every file but the build's
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if x not in (".git", "build", "bin", "node_modules")]
            files += [os.path.relpath(os.path.join(d, n), root) for n in names]
    return [f for f in files if f and not SKIP_FILES.search(f)]


def used_paths(root):
    uses = {}
    for rel in tracked_files(root):
        full = os.path.join(root, rel)
        try:
            with open(full, "rb") as fh:
                data = fh.read()
        except OSError:
            continue
        if b"\0" in data[:4096]:
            continue  # binary
        text = data.decode("utf-8", "replace")
        for lineno, line in enumerate(text.splitlines(), 1):
            for m in PATH_RE.finditer(line):
                p = m.group(0).rstrip(".")
                if p.endswith("/") and len(p) > 1:
                    p = p.rstrip("/")
                if p.count("/") < 2:
                    continue  # a bare /usr or /etc
                uses.setdefault(p, []).append("%s:%d" % (rel, lineno))
    return uses


def installed_graph():
    fmt = "${Package}\t${Essential}\t${Depends}, ${Pre-Depends}\t${Provides}\t${Status}\n"
    out = subprocess.run(["dpkg-query", "-W", "-f=" + fmt], capture_output=True, text=True, check=True)
    deps, essential, provides = {}, set(), {}
    for line in out.stdout.splitlines():
        parts = line.split("\t")
        if len(parts) != 5 or "installed" not in parts[4].split()[-1:]:
            continue
        name = parts[0]
        if parts[1] == "yes":
            essential.add(name)
        names = []
        for alt in re.split(r"[,|]", parts[2]):
            alt = re.sub(r"\(.*?\)", "", alt).strip().split(":")[0]
            if alt:
                names.append(alt)
        deps[name] = names
        for prov in parts[3].split(","):
            prov = re.sub(r"\(.*?\)", "", prov).strip()
            if prov:
                provides.setdefault(prov, []).append(name)
    return deps, essential, provides


def closure(roots, deps, provides):
    seen, todo = set(), list(roots)
    while todo:
        p = todo.pop()
        for q in [p] + provides.get(p, []):
            if q in seen:
                continue
            seen.add(q)
            todo.extend(deps.get(q, []))
    return seen


def owners(path):
    for p in (path, os.path.realpath(path)):
        r = subprocess.run(["dpkg", "-S", p], capture_output=True, text=True)
        if r.returncode == 0:
            pkgs = set()
            for line in r.stdout.splitlines():
                if line.startswith("diversion "):
                    continue
                for pkg in line.split(":", 1)[0].split(","):
                    pkgs.add(pkg.strip().split(":")[0])
            if pkgs:
                return pkgs
    return set()


def main():
    root = sys.argv[1]
    listed = []
    with open(os.path.join(root, "utils/packages.txt")) as fh:
        for line in fh:
            line = line.split("#", 1)[0].strip()
            if line:
                listed.append(line.split()[0])
    deps, essential, provides = installed_graph()
    allowed = closure(listed, deps, provides) | closure(essential, deps, provides)
    bad = 0
    uses = used_paths(root)
    for path in sorted(uses):
        where = uses[path][0] + (" and %d more" % (len(uses[path]) - 1) if len(uses[path]) > 1 else "")
        if not os.path.exists(path):
            print("BAD  %s (%s): not on this machine; no package that make deps installs has it" % (path, where))
            bad += 1
            continue
        pk = owners(path)
        good = sorted(pk & allowed)
        if good:
            print("ok   %s: %s" % (path, good[0]))
        else:
            why = ("owned by %s, not in utils/packages.txt nor a dependency of it" % ", ".join(sorted(pk))
                   if pk else "no installed package owns it")
            print("BAD  %s (%s): %s" % (path, where, why))
            bad += 1
    print("%d system paths, %d not installed by make deps" % (len(uses), bad))
    return 1 if bad or not uses else 0


if __name__ == "__main__":
    sys.exit(main())
