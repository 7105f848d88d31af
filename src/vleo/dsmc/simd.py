"""Slab test of a 4-wide BVH row's four child boxes in one vector operation (an llvmlite intrinsic).

numba emits scalar code for the four boxes (its SLP vectoriser, which would pack them, is off by default:
numba #8705), so the test is written out in LLVM IR: per axis one 4-lane load of the entry planes and one of the
exit planes (float32, widened exactly to float64), subtract the origin, multiply by the inverse direction,
then the four boxes' max / min over the axes. The products are the scalar slab test's (`bvh._axis`) in float64,
so every box is entered exactly when the scalar test enters it."""

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

F32, F64, I32 = ir.FloatType(), ir.DoubleType(), ir.IntType(32)
V4F, V4D = ir.VectorType(F32, 4), ir.VectorType(F64, 4)
ROW_WIDTH = 32  # float32 per row of the wide tree (bvh.pack_wide_rows)
PLANES_HI = 12  # column of the upper planes: lower x, y, z at 0, 4, 8, upper at 12, 16, 20
# a box is entered when tn <= tf (1 + ENTRY_SLACK) + 1e-300: the slack covers the float64 products' rounding
ENTRY_SLACK = 2.4e-15


def _maxnum(b, x, y):
    return b.select(b.fcmp_ordered(">", x, y), x, y)


def _minnum(b, x, y):
    return b.select(b.fcmp_ordered("<", x, y), x, y)


def _splat(b, s):
    v = ir.Constant(V4D, ir.Undefined)
    for lane in range(4):
        v = b.insert_element(v, s, ir.Constant(I32, lane))
    return v


@intrinsic
def box4_entry(typingctx, rows, r, nx, ny, nz, ox, oy, oz, ix, iy, iz, tmax):
    """(t0, t1, t2, t3): the entry distance of the ray o + t d (inverse direction i, no zero component) into
    each of the four child boxes of row r of `rows` (float32 (R, ROW_WIDTH)), or inf where it misses the box
    within [0, tmax]. nx, ny, nz: the column of each axis's entry planes (the lower one, 0 / 4 / 8, for a
    positive direction component, else the upper one, 12 / 16 / 20); the exit planes are the others."""
    sig = types.UniTuple(types.float64, 4)(rows, r, nx, ny, nz, ox, oy, oz, ix, iy, iz, tmax)

    def codegen(context, builder, signature, args):
        rows_v, r_v, nxv, nyv, nzv, oxv, oyv, ozv, ixv, iyv, izv, tmv = args
        ary = cgutils.create_struct_proxy(signature.args[0])(context, builder, value=rows_v)
        base = builder.mul(r_v, ir.Constant(r_v.type, ROW_WIDTH))

        def planes(col):  # four float32 planes at column col of row r, widened to float64 (exact)
            ptr = builder.gep(ary.data, [builder.add(base, col)], inbounds=True, source_etype=F32)
            return builder.fpext(builder.load(ptr, typ=V4F, align=4), V4D)

        hi_col = ir.Constant(nxv.type, PLANES_HI)
        tn = tf = None
        for near, o_s, inv_s in ((nxv, oxv, ixv), (nyv, oyv, iyv), (nzv, ozv, izv)):
            # the exit planes: the other column of the axis (near + 12 below column 12, near - 12 from it)
            far = builder.select(builder.icmp_signed("<", near, hi_col), builder.add(near, hi_col),
                                 builder.sub(near, hi_col))
            o, inv = _splat(builder, o_s), _splat(builder, inv_s)
            t_in = builder.fmul(builder.fsub(planes(near), o), inv)
            t_out = builder.fmul(builder.fsub(planes(far), o), inv)
            tn = t_in if tn is None else _maxnum(builder, tn, t_in)
            tf = t_out if tf is None else _minnum(builder, tf, t_out)
        tn = _maxnum(builder, tn, ir.Constant(V4D, [0.0] * 4))
        tf = _minnum(builder, tf, _splat(builder, tmv))
        limit = builder.fadd(builder.fmul(tf, ir.Constant(V4D, [1.0 + ENTRY_SLACK] * 4)),
                             ir.Constant(V4D, [1e-300] * 4))
        t = builder.select(builder.fcmp_ordered("<=", tn, limit), tn, ir.Constant(V4D, [float("inf")] * 4))
        lanes = [builder.extract_element(t, ir.Constant(I32, k)) for k in range(4)]
        return context.make_tuple(builder, signature.return_type, lanes)

    return sig, codegen
