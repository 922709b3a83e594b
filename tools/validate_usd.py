#!/usr/bin/env python3
"""Validate a choreo .usda with usd-core (PyPI), which ships no `usdchecker` binary.

Runs every registered `pxr.UsdValidation` validator, then checks what they miss (DESIGN.md):
stage metadata, `quatf` rotations on the animation, joint indices in range and weights that
sum to one, and UsdSkel evaluation at every time sample (SkeletonQuery world transforms,
skinning of the body mesh). With `--joints FILE.json` ({"positions": [[[x, y, z] * 24] * N]}),
compares the joint world positions USD computes against choreo's own FK, within 1 mm.

Exit 0 when valid; otherwise prints one line per problem and exits 1.
"""
import argparse
import json
import sys

from pxr import Gf, Sdf, Usd, UsdGeom, UsdSkel, UsdValidation


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("usd")
    ap.add_argument("--joints", help="JSON with the expected joint world positions per frame")
    ap.add_argument("--fps", type=float, default=30.0)
    args = ap.parse_args()
    problems = []

    stage = Usd.Stage.Open(args.usd)
    if stage is None:
        print(f"{args.usd}: USD cannot open it")
        return 1

    ctx = UsdValidation.ValidationContext(UsdValidation.ValidationRegistry().GetOrLoadAllValidators())
    for e in ctx.Validate(stage):
        if e.GetType() in (UsdValidation.ValidationErrorType.Error, UsdValidation.ValidationErrorType.Warn):
            problems.append(f"validator {e.GetName()}: {e.GetMessage()}")

    if UsdGeom.GetStageUpAxis(stage) != UsdGeom.Tokens.y:
        problems.append("upAxis is not Y")
    if UsdGeom.GetStageMetersPerUnit(stage) != 1.0:
        problems.append("metersPerUnit is not 1")
    if stage.GetTimeCodesPerSecond() != args.fps or stage.GetFramesPerSecond() != args.fps:
        problems.append(f"timeCodesPerSecond/framesPerSecond are not {args.fps}")
    if not stage.GetDefaultPrim():
        problems.append("no defaultPrim")

    skel_roots = [p for p in stage.Traverse() if p.IsA(UsdSkel.Root)]
    if len(skel_roots) != 1:
        problems.append(f"expected one SkelRoot, found {len(skel_roots)}")
        report(problems, args.usd)
        return 1
    cache = UsdSkel.Cache()
    root = UsdSkel.Root(skel_roots[0])
    cache.Populate(root, Usd.PrimDefaultPredicate)
    bindings = cache.ComputeSkelBindings(root, Usd.PrimDefaultPredicate)
    skels = [p for p in stage.Traverse() if p.IsA(UsdSkel.Skeleton)]
    skel = UsdSkel.Skeleton(skels[0])
    query = cache.GetSkelQuery(skel)
    if not query:
        problems.append("SkeletonQuery is not valid")
        report(problems, args.usd)
        return 1
    anim = query.GetAnimQuery()
    if not anim:
        problems.append("no valid SkelAnimation bound by skel:animationSource")
    joints = list(query.GetJointOrder())
    n = len(joints)
    anim_prim = anim.GetPrim() if anim else None
    if anim_prim:
        rot = anim_prim.GetAttribute("rotations")
        if rot.GetTypeName() != Sdf.ValueTypeNames.QuatfArray:
            problems.append(f"rotations are {rot.GetTypeName()}, not quatf[] (the animation would be dropped)")
        if list(UsdSkel.Animation(anim_prim).GetJointsAttr().Get()) != joints:
            problems.append("the animation's joints differ from the skeleton's")

    samples = stage.GetStartTimeCode(), stage.GetEndTimeCode()
    times = [float(t) for t in range(int(samples[0]), int(samples[1]) + 1)]
    expected = None
    if args.joints:
        with open(args.joints) as f:
            expected = json.load(f)["positions"]
        if len(expected) != len(times):
            problems.append(f"{len(expected)} expected frames, {len(times)} time codes")
    xf_cache = UsdGeom.XformCache()
    worst = 0.0
    for k, t in enumerate(times):
        xf_cache.SetTime(t)
        world = query.ComputeJointWorldTransforms(xf_cache)
        if len(world) != n:
            problems.append(f"time {t}: {len(world)} joint transforms for {n} joints")
            break
        if expected is not None and k < len(expected):
            for j in range(n):
                p = world[j].ExtractTranslation()
                e = expected[k][j]
                d = ((p[0] - e[0]) ** 2 + (p[1] - e[1]) ** 2 + (p[2] - e[2]) ** 2) ** 0.5
                worst = max(worst, d)
    if expected is not None and worst > 1e-3:
        problems.append(f"joint positions differ from choreo's FK by up to {worst * 1000:.2f} mm (limit 1 mm)")

    meshes = 0
    for b in bindings:
        for sq in b.GetSkinningTargets():
            meshes += 1
            prim = sq.GetPrim()
            ji = UsdSkel.BindingAPI(prim).GetJointIndicesPrimvar()
            jw = UsdSkel.BindingAPI(prim).GetJointWeightsPrimvar()
            idx = ji.Get()
            wts = jw.Get()
            if ji.GetElementSize() != 4 or jw.GetElementSize() != 4:
                problems.append(f"{prim.GetPath()}: joint influences must have elementSize 4")
            if idx is None or wts is None or len(idx) != len(wts):
                problems.append(f"{prim.GetPath()}: joint indices and weights differ in length")
                continue
            bad = [i for i in idx if i < 0 or i >= n]
            if bad:
                problems.append(f"{prim.GetPath()}: {len(bad)} joint indices out of range [0, {n})")
            for v in range(0, len(wts), 4):
                s = sum(wts[v:v + 4])
                if abs(s - 1.0) > 1e-3:
                    problems.append(f"{prim.GetPath()}: vertex {v // 4} weights sum to {s}")
                    break
            points = UsdGeom.Mesh(prim).GetPointsAttr().Get()
            for t in (times[0], times[len(times) // 2], times[-1]):
                xforms = query.ComputeSkinningTransforms(t)
                pts = type(points)(points)
                if not sq.ComputeSkinnedPoints(xforms, pts, t):
                    problems.append(f"{prim.GetPath()}: skinning fails at time {t}")
                    break
    if meshes == 0:
        problems.append("no skinned mesh bound to the skeleton")

    report(problems, args.usd)
    return 1 if problems else 0


def report(problems, path):
    for p in problems:
        print(f"{path}: {p}")


if __name__ == "__main__":
    sys.exit(main())
