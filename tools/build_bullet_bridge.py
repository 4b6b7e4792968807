"""Build xt28's pybullet bridge (xt28_sim/physics/bullet_bridge.cpp) against the installed pybullet.

The bridge is a pybullet plugin: its headers come from the source distribution of the very
pybullet version installed (downloaded once into build/, only its headers are used), and it
links to the installed pybullet module, whose C API it calls. Run by `make`. Without the bridge
the simulator still runs, through pybullet's Python API, about twice as slow.
Usage: python tools/build_bullet_bridge.py [output]
"""

from __future__ import annotations

import importlib.metadata
import os
import shutil
import subprocess
import sys
import tarfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "xt28_sim" / "physics" / "bullet_bridge.cpp"
OUTPUT = ROOT / "xt28_sim" / "physics" / "xt28-bullet-bridge.so"
HEADERS = "examples/SharedMemory"


def headers(version: str) -> Path:
    """The pybullet sdist's SharedMemory headers, fetched and unpacked into build/ once."""
    build = ROOT / "build"
    unpacked = build / f"pybullet-{version}-headers"
    if (unpacked / HEADERS / "PhysicsClientC_API.h").exists():
        return unpacked / HEADERS
    archive = build / f"pybullet-{version}.tar.gz"
    if not archive.exists():
        print(f"fetching the pybullet {version} source distribution for its headers ...")
        subprocess.run([sys.executable, "-m", "pip", "download", "--quiet", "--no-deps",
                        "--no-binary", ":all:", "--no-build-isolation", "-d", str(build),
                        f"pybullet=={version}"], check=True)  # fmt: skip
    prefix = f"pybullet-{version}/{HEADERS}/"
    with tarfile.open(archive) as tar:
        for member in tar.getmembers():
            if not (member.isfile() and member.name.startswith(prefix)
                    and member.name.endswith(".h")):  # fmt: skip
                continue
            member.name = member.name.removeprefix(f"pybullet-{version}/")
            tar.extract(member, unpacked, filter="data")
    return unpacked / HEADERS


def main() -> None:
    output = Path(sys.argv[1]) if len(sys.argv) > 1 else OUTPUT
    compiler = os.environ.get("CXX") or shutil.which("c++") or shutil.which("g++")
    if compiler is None:
        sys.exit("the pybullet bridge needs a C++ compiler (c++, g++ or $CXX): install one "
                 "(Debian: apt install g++) and run make again")  # fmt: skip
    from xt28_sim.physics.bullet import pybullet

    module = Path(pybullet.__file__).resolve()
    include = headers(importlib.metadata.version("pybullet"))
    built = output.with_suffix(".tmp.so")
    subprocess.run([compiler, "-O2", "-shared", "-fPIC", "-std=c++11", f"-I{include}",
                    str(SOURCE), "-o", str(built), str(module),
                    f"-Wl,-rpath,{module.parent}"], check=True)  # fmt: skip
    built.replace(output)
    print(f"built {output.relative_to(ROOT) if output.is_relative_to(ROOT) else output}")


if __name__ == "__main__":
    main()
