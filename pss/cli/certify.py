"""``pss certify A --da=-5:5 --de=-1:1``: prove (ball arithmetic) that no jump can occur anywhere in a box
of controls, or give a counterexample; a progress line on stderr while it works."""

from __future__ import annotations

from .common import csv_target, emit, parse_range, value_or_range

UNITS = {"p_lo": "rad/s", "p_hi": "rad/s"}


def add_arguments(p) -> None:
    p.add_argument("airplane", help="built-in name (A, B, C, D) or path to an airplane YAML file")
    p.add_argument("--da", default="-25:25", help="aileron range LOW:HIGH, deg (use --da=-25:25)")
    p.add_argument("--de", default="0", help="elevator, deg: a range LOW:HIGH or one value")
    p.add_argument("--dr", default="0", help="rudder, deg: a range LOW:HIGH or one value")
    p.add_argument("--degree", type=int, choices=(5, 9), default=5,
                   help="5: Eq. (16), qr term dropped; 9: Eq. (15), with qr")
    p.add_argument("--level", choices=("basic", "unique"), default="basic",
                   help="basic: the basic branch exists, no fold, attractor; unique: and no other solution")
    p.add_argument("--max-pieces", type=int, default=4000, help="budget of control pieces (default 4000)")
    p.add_argument("--csv", help="write the record of pieces to this CSV file")


def run(args) -> None:
    csv_target(args.csv)
    da, de, dr = parse_range(args.da), value_or_range(args.de, "--de"), value_or_range(args.dr, "--dr")
    from rich.console import Console

    from .. import api

    ap = api.load_airplane(args.airplane)
    console = Console(stderr=True)
    with console.status("certifying ...") as status:
        def progress(n, waiting):
            if n % 25 == 0:
                status.update(f"certifying: {n} pieces examined, {waiting} waiting")

        res = api.certify(ap, da_deg=da, de_deg=de, dr_deg=dr, degree=args.degree, level=args.level,
                          max_pieces=args.max_pieces, progress=progress)
    box = ", ".join(f"{k.removesuffix('_deg')} {v[0]:g}..{v[1]:g} deg" if v[0] != v[1]
                    else f"{k.removesuffix('_deg')} {v[0]:g} deg" for k, v in res.box_deg.items())
    print(f"{ap.name}: level {res.level}, degree {res.degree}, box {box}: {res.status.upper()}")
    if res.witness:
        w = res.witness
        print(f"  witness: da = {w['da_deg']:.6g} deg, de = {w['de_deg']:.6g} deg, dr = {w['dr_deg']:.6g} deg: "
              f"{w['reason']}")
    n_open = len(res.open_pieces)
    import math

    bound = (f"root bound |p| < {res.root_bound:.4g} rad/s" if math.isfinite(res.root_bound)
             else "root bound not computed")  # a counterexample found before the first piece
    print(f"  {bound}; {res.cells_examined} pieces examined, "
          f"{len(res.pieces) - n_open} proved, {n_open} open" + (f" ({res.reason})" if res.reason else ""))
    if args.csv:
        emit(res.pieces, args.csv)
    elif n_open:
        emit(res.open_pieces.head(20), None, units=UNITS)
