"""A software prefetch of an array row: a hint to the CPU, with no effect on results.

At large N the event loop's particles sit at random places of a state much larger than
the cache, and each event's loads depend on the previous ones (the event's particle,
its partner, their lists, the listed particles), so the CPU cannot overlap the misses
itself. :func:`prefetch_row` asks for the cache line holding ``array[i, 0]`` (or
``array[i]``) ahead of its use; it never faults (LLVM's ``llvm.prefetch``).
"""

from __future__ import annotations

import llvmlite.ir as ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def prefetch_row(typingctx, array, i):
    """Prefetch the first element of row ``i`` of a 1-D or 2-D array (read, keep)."""
    if not isinstance(array, types.Array) or not isinstance(i, types.Integer):
        return None
    sig = types.void(array, i)

    def codegen(context, builder, signature, args):
        aryty, idxty = signature.args
        ary = context.make_array(aryty)(context, builder, args[0])
        index = context.cast(builder, args[1], idxty, types.intp)
        zero = context.get_constant(types.intp, 0)
        ptr = cgutils.get_item_pointer2(
            context,
            builder,
            data=ary.data,
            shape=cgutils.unpack_tuple(builder, ary.shape),
            strides=cgutils.unpack_tuple(builder, ary.strides),
            layout=aryty.layout,
            inds=[index] + [zero] * (aryty.ndim - 1),
            wraparound=False,
            boundscheck=False,
        )
        i8p = ir.IntType(8).as_pointer()
        i32 = ir.IntType(32)
        fnty = ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "llvm.prefetch.p0")
        # read access, high temporal locality, data cache
        builder.call(fn, [builder.bitcast(ptr, i8p), i32(0), i32(3), i32(1)])
        return context.get_dummy_value()

    return sig, codegen
