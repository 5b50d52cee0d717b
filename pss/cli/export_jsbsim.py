"""``pss export-jsbsim [AIRPLANE ...] --out DIR``: JSBSim models (``aircraft/<name>/<name>.xml``)."""

from __future__ import annotations

from .common import output_folder


def add_arguments(p) -> None:
    p.add_argument("airplanes", nargs="*", metavar="AIRPLANE",
                   help="built-in name or airplane YAML path (default: every built-in airplane)")
    p.add_argument("--out", default="jsbsim_models", help="JSBSim root folder to write (default: jsbsim_models)")


def run(args) -> None:
    output_folder(args.out)
    from ..jsbsim_bridge.export import export_builtin_airplanes

    for path in export_builtin_airplanes(args.out, args.airplanes):
        print(f"wrote {path}")
