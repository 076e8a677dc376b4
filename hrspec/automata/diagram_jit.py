"""The product walk and the minimisation of :mod:`hrspec.automata.diagram` compiled with
numba, for large diagrams.

:func:`product_pruned` and :func:`minimize` return exactly what the pure-Python
``hrspec.automata.diagram.product_pruned`` and ``minimize_diagram`` return (the same states,
nodes and numbering), on diagrams given as int32 arrays: ``lev``, ``lo``, ``hi`` (a node's
level and children; a child ``< 0`` is the leaf of state ``~child``) and ``roots``.

The kernels are compiled on first use and their machine code is cached on disk (numba's
``cache=True``); importing this module imports numba and numpy and :func:`warm_up` loads the
kernels (0.7-0.9 s of CPU together, see ``hrspec.automata.diagram.load_kernels``), so
:mod:`hrspec.automata.diagram` loads them only once the diagrams of a process are large
enough to pay for that.
"""

from __future__ import annotations

import time

import numba
import numpy as np

__all__ = ["product_pruned", "minimize", "warm_up", "MAX_GUARD_ATOMS"]

_jit = numba.njit(cache=True, nogil=True)

#: Most atoms of a diagram whose levels are not sorted that :func:`minimize` numbers
#: canonically (a path's letter is a 63-bit weight).
MAX_GUARD_ATOMS = 62

_U1 = np.uint64(0x9E3779B97F4A7C15)
_U2 = np.uint64(0xC2B2AE3D27D4EB4F)
_U3 = np.uint64(0x165667B19E3779F9)
_OFF = 1 << 31
_TOO_MANY = -1  # status of the product: more than max_states states


@_jit
def _mix(a, b, c):
    h = (np.uint64(a + _OFF) * _U1) ^ (np.uint64(b + _OFF) * _U2) ^ (np.uint64(c + _OFF) * _U3)
    return h ^ (h >> np.uint64(29))


@_jit
def _grown(a, used):
    out = np.empty(2 * a.shape[0], a.dtype)
    out[:used] = a[:used]
    return out


@_jit
def _slot3(slots, tl, tlo, thi, lev, lo, hi):
    """The slot of ``(lev, lo, hi)`` in the open-addressing index ``slots`` of the triples
    ``tl, tlo, thi``: the slot holding it, or the empty slot where it goes."""
    mask = np.uint64(slots.shape[0] - 1)
    i = np.int64(_mix(lev, lo, hi) & mask)
    while True:
        e = slots[i]
        if e < 0 or (tl[e] == lev and tlo[e] == lo and thi[e] == hi):
            return i
        i = (i + 1) & (slots.shape[0] - 1)


@_jit
def _reindex3(tl, tlo, thi, count, size):
    slots = np.full(size, -1, np.int32)
    for e in range(count):
        slots[_slot3(slots, tl, tlo, thi, tl[e], tlo[e], thi[e])] = e
    return slots


@_jit
def _slot1(keys, k):
    mask = np.uint64(keys.shape[0] - 1)
    i = np.int64(_mix(k, 0, 0) & mask)
    while keys[i] != -1 and keys[i] != k:
        i = (i + 1) & (keys.shape[0] - 1)
    return i


@_jit
def _rehash1(keys, vals, size):
    nk = np.full(size, -1, np.int64)
    nv = np.empty(size, vals.dtype)
    for i in range(keys.shape[0]):
        if keys[i] != -1:
            j = _slot1(nk, keys[i])
            nk[j] = keys[i]
            nv[j] = vals[i]
    return nk, nv


# --- product -------------------------------------------------------------------------------


@_jit
def _memo_slot(mem, k):
    """The slot of key ``k`` in the open-addressing table ``mem`` (rows ``[key, value]``,
    key -1: empty): the slot holding it or the empty one where it goes."""
    mask = mem.shape[0] - 1
    h = np.uint64(k) * _U1
    i = np.int64(h ^ (h >> np.uint64(32))) & mask
    while mem[i, 0] != -1 and mem[i, 0] != k:
        i = (i + 1) & mask
    return i


@_jit
def _memo_grown(mem):
    out = np.full((2 * mem.shape[0], 2), -1, np.int64)
    for i in range(mem.shape[0]):
        if mem[i, 0] != -1:
            j = _memo_slot(out, mem[i, 0])
            out[j, 0] = mem[i, 0]
            out[j, 1] = mem[i, 1]
    return out


@_jit
def _product(alev, alo, ahi, aroots, doma, blev, blo, bhi, broots, domb, big, max_states):
    """``(status, lev, lo, hi, nnodes, roots, pa, pb, nstates)``: the pruned product from the
    pair of initial states (pair ``(-1, -1)``: the sink that decides the operation)."""
    na, nb = aroots.shape[0], broots.shape[0]
    width = np.int64(blev.shape[0] + nb + 1)
    off = np.int64(nb) + (na + 1) * width
    cap = 256
    while cap < 2 * (alev.shape[0] + blev.shape[0] + na + nb):
        cap *= 2
    mem = np.full((cap, 2), -1, np.int64)  # (u, v) -> its node or leaf
    mcount = 0
    smem = np.full((1 << 10, 2), -1, np.int64)  # pair of states -> state
    pa = np.empty(64, np.int32)
    pb = np.empty(64, np.int32)
    sink = -1
    olev = np.empty(1 << 10, np.int32)
    olo = np.empty(1 << 10, np.int32)
    ohi = np.empty(1 << 10, np.int32)
    oslots = np.full(1 << 11, -1, np.int32)
    nn = 0
    roots = np.empty(64, np.int32)
    # frames of the walk: the pair, phase (0 new, 1 low child done, 2 high child done),
    # level, high child pair, low child's node
    fu = np.empty(big + 2, np.int32)
    fv = np.empty(big + 2, np.int32)
    fph = np.empty(big + 2, np.int32)
    flev = np.empty(big + 2, np.int32)
    fu1 = np.empty(big + 2, np.int32)
    fv1 = np.empty(big + 2, np.int32)
    fr0 = np.empty(big + 2, np.int32)
    if doma[0] or domb[0]:
        sink = 0
        pa[0] = -1
        pb[0] = -1
    else:
        k = _memo_slot(smem, 0)
        smem[k, 0] = 0
        smem[k, 1] = 0
        pa[0] = 0
        pb[0] = 0
    nst = 1
    head = 0
    while head < nst:
        if head >= roots.shape[0]:
            roots = _grown(roots, head)
        if pa[head] < 0:
            roots[head] = ~head
            head += 1
            continue
        fu[0], fv[0], fph[0] = aroots[pa[head]], broots[pb[head]], 0
        sp = 1
        ret = 0
        while sp > 0:
            f = sp - 1
            ph = fph[f]
            if ph == 1:
                fr0[f] = ret
                fph[f] = 2
                fu[sp], fv[sp], fph[sp] = fu1[f], fv1[f], 0
                sp += 1
                continue
            u, v = fu[f], fv[f]
            key = np.int64(u) * width + v + off
            if ph == 2:
                r0, r1 = fr0[f], ret
                if r0 == r1:
                    r = r0
                else:
                    s = _slot3(oslots, olev, olo, ohi, flev[f], r0, r1)
                    r = oslots[s]
                    if r < 0:
                        if nn >= olev.shape[0]:
                            olev = _grown(olev, nn)
                            olo = _grown(olo, nn)
                            ohi = _grown(ohi, nn)
                        olev[nn], olo[nn], ohi[nn] = flev[f], r0, r1
                        oslots[s] = nn
                        r = nn
                        nn += 1
                        if 2 * nn > oslots.shape[0]:
                            oslots = _reindex3(olev, olo, ohi, nn, 2 * oslots.shape[0])
            else:
                j = _memo_slot(mem, key)
                if mem[j, 0] == key:
                    ret = np.int32(mem[j, 1])
                    sp -= 1
                    continue
                if (u < 0 and doma[~u]) or (v < 0 and domb[~v]):
                    if sink < 0:
                        if nst >= max_states:
                            return (_TOO_MANY, olev, olo, ohi, nn, roots, pa, pb, nst)
                        if nst >= pa.shape[0]:
                            pa = _grown(pa, nst)
                            pb = _grown(pb, nst)
                        sink = nst
                        pa[nst] = -1
                        pb[nst] = -1
                        nst += 1
                    r = ~sink
                elif u < 0 and v < 0:
                    pk = np.int64(~u) * nb + ~v
                    k = _memo_slot(smem, pk)
                    if smem[k, 0] != pk:
                        if nst >= max_states:
                            return (_TOO_MANY, olev, olo, ohi, nn, roots, pa, pb, nst)
                        if nst >= pa.shape[0]:
                            pa = _grown(pa, nst)
                            pb = _grown(pb, nst)
                        smem[k, 0] = pk
                        smem[k, 1] = nst
                        pa[nst] = ~u
                        pb[nst] = ~v
                        r = ~nst
                        nst += 1
                        if 2 * nst > smem.shape[0]:
                            smem = _memo_grown(smem)
                    else:
                        r = ~np.int32(smem[k, 1])
                else:
                    lu = alev[u] if u >= 0 else big
                    lv = blev[v] if v >= 0 else big
                    if lu < lv:
                        u0, v0, fu1[f], fv1[f], flev[f] = alo[u], v, ahi[u], v, lu
                    elif lv < lu:
                        u0, v0, fu1[f], fv1[f], flev[f] = u, blo[v], u, bhi[v], lv
                    else:
                        u0, v0, fu1[f], fv1[f], flev[f] = alo[u], blo[v], ahi[u], bhi[v], lu
                    fph[f] = 1
                    fu[sp], fv[sp], fph[sp] = u0, v0, 0
                    sp += 1
                    continue
            j = _memo_slot(mem, key)
            mem[j, 0] = key
            mem[j, 1] = r
            mcount += 1
            if 2 * mcount > mem.shape[0]:
                mem = _memo_grown(mem)
            ret = r
            sp -= 1
        roots[head] = ret
        head += 1
    return (0, olev, olo, ohi, nn, roots, pa, pb, nst)


def product_pruned(a, b, dom_a, dom_b, big, max_states):
    """The pruned product of the arrays ``a`` and ``b`` (``(lev, lo, hi, roots)``, levels
    already those of the product), ``dom_a``/``dom_b`` the states that decide the operation;
    ``None`` beyond ``max_states`` states, else ``(lev, lo, hi, roots, pa, pb)`` (``pa[s]``,
    ``pb[s]``: the pair of state ``s``, ``-1`` for the deciding sink)."""
    st, lev, lo, hi, nn, roots, pa, pb, ns = _product(*a, dom_a, *b, dom_b, big, max_states)
    if st == _TOO_MANY:
        return None
    return lev[:nn], lo[:nn], hi[:nn], roots[:ns], pa[:ns], pb[:ns]


# --- minimisation ----------------------------------------------------------------------------


@_jit
def _ck(c, nkey, lkey):
    return nkey[c] if c >= 0 else lkey[~c]


@_jit
def _intern(state, tl, tlo, thi, slots, lev, kl, kh):
    """The key of ``(lev, kl, kh)`` (a new one when absent); ``state[0]``: the table's size.
    Returns ``(key, tl, tlo, thi, slots)`` (the arrays possibly grown)."""
    if kl == kh:
        return kl, tl, tlo, thi, slots
    s = _slot3(slots, tl, tlo, thi, lev, kl, kh)
    e = slots[s]
    if e >= 0:
        return e, tl, tlo, thi, slots
    c = state[0]
    if c >= tl.shape[0]:
        tl = _grown(tl, c)
        tlo = _grown(tlo, c)
        thi = _grown(thi, c)
    tl[c] = lev
    tlo[c] = kl
    thi[c] = kh
    slots[s] = c
    state[0] = c + 1
    if 2 * (c + 1) > slots.shape[0]:
        slots = _reindex3(tl, tlo, thi, c + 1, 2 * slots.shape[0])
    return c, tl, tlo, thi, slots


@_jit
def _split(elems, pos, bstart, bend, block, sig, touched, ntouched, nblocks, moved):
    """Split each touched block by ``sig``: the largest part keeps the block's number, the
    others get new ones.  Returns ``(nblocks, nmoved)``; the moved states are in ``moved``."""
    nmoved = 0
    for t in range(ntouched):
        b = touched[t]
        s, e = bstart[b], bend[b]
        if e - s < 2:
            continue
        seg = elems[s:e].copy()
        keys = sig[seg]
        order = np.argsort(keys, kind="mergesort")
        seg = seg[order]
        keys = keys[order]
        if keys[0] == keys[-1]:
            continue
        # the runs of equal signatures; the longest keeps ``b``
        best, best_len, i = 0, 0, 0
        while i < seg.shape[0]:
            j = i
            while j < seg.shape[0] and keys[j] == keys[i]:
                j += 1
            if j - i > best_len:
                best, best_len = i, j - i
            i = j
        i = 0
        while i < seg.shape[0]:
            j = i
            while j < seg.shape[0] and keys[j] == keys[i]:
                j += 1
            if i == best:
                nb = b
            else:
                nb = nblocks
                nblocks += 1
            bstart[nb] = s + i
            bend[nb] = s + j
            for k in range(i, j):
                q = seg[k]
                elems[s + k] = q
                pos[q] = s + k
                if nb != b:
                    block[q] = nb
                    moved[nmoved] = q
                    nmoved += 1
            i = j
    return nblocks, nmoved


@_jit
def _csr(n, src, dst):
    """Rows ``0..n-1``: the ``dst`` of the pairs ``(src, dst)``."""
    off = np.zeros(n + 1, np.int32)
    for i in range(src.shape[0]):
        off[src[i] + 1] += 1
    for i in range(n):
        off[i + 1] += off[i]
    fill = off[:-1].copy()
    out = np.empty(src.shape[0], np.int32)
    for i in range(src.shape[0]):
        out[fill[src[i]]] = dst[i]
        fill[src[i]] += 1
    return off, out


@_jit
def _heap_push(heap, size, x):
    i = size
    heap[i] = x
    while i > 0:
        p = (i - 1) >> 1
        if heap[p] <= x:
            break
        heap[i] = heap[p]
        i = p
    heap[i] = x


@_jit
def _heap_pop(heap, size):
    top = heap[0]
    size -= 1
    x = heap[size]
    i = 0
    while True:
        c = 2 * i + 1
        if c >= size:
            break
        if c + 1 < size and heap[c + 1] < heap[c]:
            c += 1
        if heap[c] >= x:
            break
        heap[i] = heap[c]
        i = c
    if size > 0:
        heap[i] = x
    return top


@_jit
def _refine(lev, lo, hi, roots, block, nkey, lkey, tabs, state):
    """Refine ``block`` to the coarsest stable partition, keeping the keys of the nodes
    (``nkey``; leaves ``lkey``) and the table ``tabs`` up to date.  Returns
    ``(alone, tabs)``: ``alone`` when every state ends alone in its block."""
    n = roots.shape[0]
    nn = lev.shape[0]
    tl, tlo, thi, slots = tabs
    nblocks = 0
    for q in range(n):
        nblocks = max(nblocks, block[q] + 1)
    size = np.zeros(nblocks, np.int32)
    for q in range(n):
        size[block[q]] += 1
    cap = n + 2
    bstart = np.zeros(cap, np.int32)
    bend = np.zeros(cap, np.int32)
    acc = 0
    for b in range(nblocks):
        bstart[b] = acc
        bend[b] = acc
        acc += size[b]
    elems = np.empty(n, np.int32)
    pos = np.empty(n, np.int32)
    for q in range(n):
        b = block[q]
        elems[bend[b]] = q
        pos[q] = bend[b]
        bend[b] += 1
    sig = np.empty(n, np.int64)
    for q in range(n):
        sig[q] = _ck(roots[q], nkey, lkey)
    touched = np.empty(cap, np.int32)
    tstamp = np.full(cap, -1, np.int32)
    ntouched = 0
    for b in range(nblocks):
        if size[b] > 0:
            touched[ntouched] = b
            ntouched += 1
    live = ntouched
    moved = np.empty(n, np.int32)
    have_rev = False
    poff = np.zeros(1, np.int32)
    pl = np.zeros(1, np.int32)
    loff = np.zeros(1, np.int32)
    ll = np.zeros(1, np.int32)
    roff = np.zeros(1, np.int32)
    rl = np.zeros(1, np.int32)
    qstamp = np.full(nn, -1, np.int32)
    astamp = np.full(n, -1, np.int32)
    heap = np.empty(nn + 1, np.int32)
    affected = np.empty(n, np.int32)
    rnd = 0
    while ntouched > 0:
        rnd += 1
        before = nblocks
        nblocks, nmoved = _split(elems, pos, bstart, bend, block, sig, touched, ntouched,
                                 nblocks, moved)
        live += nblocks - before
        if live == n:
            return True, (tl, tlo, thi, slots)
        for i in range(nmoved):
            q = moved[i]
            lkey[q] = ~block[q]
        ntouched = 0
        if n < 256 or 8 * nmoved > n:
            for i in range(nn):
                k, tl, tlo, thi, slots = _intern(state, tl, tlo, thi, slots, lev[i],
                                                 _ck(lo[i], nkey, lkey), _ck(hi[i], nkey, lkey))
                nkey[i] = k
            for q in range(n):
                s = _ck(roots[q], nkey, lkey)
                if s != sig[q]:
                    sig[q] = s
                    b = block[q]
                    if tstamp[b] != rnd:
                        tstamp[b] = rnd
                        touched[ntouched] = b
                        ntouched += 1
            continue
        if not have_rev:
            have_rev = True
            m = 0
            for i in range(nn):
                m += (lo[i] >= 0) + (hi[i] >= 0)
            src = np.empty(m, np.int32)
            dst = np.empty(m, np.int32)
            lsrc = np.empty(2 * nn - m, np.int32)
            ldst = np.empty(2 * nn - m, np.int32)
            a = 0
            c = 0
            for i in range(nn):
                for ch in (lo[i], hi[i]):
                    if ch >= 0:
                        src[a] = ch
                        dst[a] = i
                        a += 1
                    else:
                        lsrc[c] = ~ch
                        ldst[c] = i
                        c += 1
            poff, pl = _csr(nn, src, dst)
            loff, ll = _csr(n, lsrc, ldst)
            rsrc = np.empty(n, np.int32)
            rdst = np.empty(n, np.int32)
            for q in range(n):
                r = roots[q]
                rsrc[q] = r if r >= 0 else nn + ~r
                rdst[q] = q
            roff, rl = _csr(nn + n, rsrc, rdst)
        naff = 0
        hsize = 0
        for i in range(nmoved):
            t = moved[i]
            for k in range(roff[nn + t], roff[nn + t + 1]):
                q = rl[k]
                if astamp[q] != rnd:
                    astamp[q] = rnd
                    affected[naff] = q
                    naff += 1
            for k in range(loff[t], loff[t + 1]):
                p = ll[k]
                if qstamp[p] != rnd:
                    qstamp[p] = rnd
                    _heap_push(heap, hsize, p)
                    hsize += 1
        while hsize > 0:
            i = _heap_pop(heap, hsize)
            hsize -= 1
            k, tl, tlo, thi, slots = _intern(state, tl, tlo, thi, slots, lev[i],
                                             _ck(lo[i], nkey, lkey), _ck(hi[i], nkey, lkey))
            if k != nkey[i]:
                nkey[i] = k
                for j in range(roff[i], roff[i + 1]):
                    q = rl[j]
                    if astamp[q] != rnd:
                        astamp[q] = rnd
                        affected[naff] = q
                        naff += 1
                for j in range(poff[i], poff[i + 1]):
                    p = pl[j]
                    if qstamp[p] != rnd:
                        qstamp[p] = rnd
                        _heap_push(heap, hsize, p)
                        hsize += 1
        for j in range(naff):
            q = affected[j]
            s = _ck(roots[q], nkey, lkey)
            if s != sig[q]:
                sig[q] = s
                b = block[q]
                if tstamp[b] != rnd:
                    tstamp[b] = rnd
                    touched[ntouched] = b
                    ntouched += 1
    return False, (tl, tlo, thi, slots)


@_jit
def _fresh(ql, qlo, qhi, root, new_id, done, mark, weight, by_guards, stamp, dist, call,
           out, reach):
    """The leaves (blocks) under ``root`` without a number, in least-letter order; returns
    their count (in ``out``).  ``by_guards``: the levels are not sorted and ``weight[lev]``
    is the weight of a level's atom in a letter."""
    nout = 0
    nreach = 0
    stack = reach[reach.shape[0] // 2:]  # upper half: the stack; lower half: reached nodes
    sp = 1
    stack[0] = root
    while sp > 0:
        sp -= 1
        r = stack[sp]
        if r < 0:
            b = ~r
            if new_id[b] < 0 and mark[b] != call:
                mark[b] = call
                out[nout] = b
                nout += 1
        elif not done[r]:
            done[r] = True
            if by_guards:
                reach[nreach] = r
                nreach += 1
            stack[sp] = qhi[r]
            stack[sp + 1] = qlo[r]
            sp += 2
    if not by_guards or nout <= 1:
        return nout
    # lightest paths, parents (greater indices) first
    rs = np.sort(reach[:nreach])[::-1]
    nq = ql.shape[0]
    if root >= 0:
        stamp[root] = call
        dist[root] = 0
    for x in range(rs.shape[0]):
        r = rs[x]
        w = dist[r]
        for side in range(2):
            c = qlo[r] if side == 0 else qhi[r]
            cw = w if side == 0 else w + weight[ql[r]]
            i = c if c >= 0 else nq + ~c
            if stamp[i] != call or cw < dist[i]:
                stamp[i] = call
                dist[i] = cw
    keys = np.empty(nout, np.int64)
    for x in range(nout):
        keys[x] = dist[nq + out[x]]
    order = np.argsort(keys)
    tmp = out[:nout][order].copy()
    out[:nout] = tmp
    return nout


@_jit
def _number(ql, qlo, qhi, rootkey, initial_block, nblocks, weight, by_guards):
    """The blocks in canonical breadth-first order and their new numbers."""
    nq = ql.shape[0]
    new_id = np.full(nblocks, -1, np.int32)
    order = np.empty(nblocks, np.int32)
    done = np.zeros(nq, np.bool_)
    mark = np.full(nblocks, -1, np.int32)
    stamp = np.full(nq + nblocks, -1, np.int32)
    dist = np.zeros(nq + nblocks, np.int64)
    out = np.empty(nblocks, np.int32)
    reach = np.empty(2 * nq + 4, np.int32)
    new_id[initial_block] = 0
    order[0] = initial_block
    norder = 1
    i = 0
    while i < norder:
        k = _fresh(ql, qlo, qhi, rootkey[order[i]], new_id, done, mark, weight, by_guards,
                   stamp, dist, i, out, reach)
        for x in range(k):
            new_id[out[x]] = norder
            order[norder] = out[x]
            norder += 1
        i += 1
    return order[:norder], new_id


@_jit
def _canonical(ql, qlo, qhi, roots, leaf_id):
    """The sub-diagram of ``roots`` with leaf ``~b`` renamed ``~leaf_id[b]``, nodes in
    post-order (low child first) from the roots in order."""
    nq = ql.shape[0]
    index = np.full(nq, -1, np.int32)
    olev = np.empty(nq, np.int32)
    olo = np.empty(nq, np.int32)
    ohi = np.empty(nq, np.int32)
    nout = 0
    newroots = np.empty(roots.shape[0], np.int32)
    stack = np.empty(nq + 1, np.int32)
    for x in range(roots.shape[0]):
        root = roots[x]
        sp = 1
        stack[0] = root
        while sp > 0:
            r = stack[sp - 1]
            if r < 0 or index[r] >= 0:
                sp -= 1
                continue
            lo, hi = qlo[r], qhi[r]
            ilo = ~leaf_id[~lo] if lo < 0 else index[lo]
            ihi = ~leaf_id[~hi] if hi < 0 else index[hi]
            if (lo >= 0 and ilo < 0) or (hi >= 0 and ihi < 0):
                if hi >= 0 and ihi < 0:
                    stack[sp] = hi
                    sp += 1
                if lo >= 0 and ilo < 0:
                    stack[sp] = lo
                    sp += 1
                continue
            sp -= 1
            index[r] = nout
            olev[nout] = ql[r]
            olo[nout] = ilo
            ohi[nout] = ihi
            nout += 1
        newroots[x] = index[root] if root >= 0 else ~leaf_id[~root]
    return olev[:nout], olo[:nout], ohi[:nout], newroots


@_jit
def _minimize(lev, lo, hi, roots, acc, initial, merge, weight, by_guards):
    n = roots.shape[0]
    nn = lev.shape[0]
    block = np.empty(n, np.int32)
    for q in range(n):
        block[q] = acc[q] if merge else q
    nkey = np.empty(nn, np.int32)
    lkey = np.empty(n, np.int32)
    for q in range(n):
        lkey[q] = ~block[q]
    cap = 1 << 10
    tl = np.empty(cap, np.int32)
    tlo = np.empty(cap, np.int32)
    thi = np.empty(cap, np.int32)
    slots = np.full(2 * cap, -1, np.int32)
    state = np.zeros(1, np.int64)
    for i in range(nn):
        k, tl, tlo, thi, slots = _intern(state, tl, tlo, thi, slots, lev[i],
                                         _ck(lo[i], nkey, lkey), _ck(hi[i], nkey, lkey))
        nkey[i] = k
    alone = False
    if merge:
        alone, tabs = _refine(lev, lo, hi, roots, block, nkey, lkey, (tl, tlo, thi, slots),
                              state)
        tl, tlo, thi, slots = tabs
    if alone:  # the quotient is the diagram itself
        for q in range(n):
            block[q] = q
        ql, qlo, qhi = lev, lo, hi
        rootkey = roots.copy()
        nblocks = n
    else:
        c = state[0]
        ql, qlo, qhi = tl[:c], tlo[:c], thi[:c]
        nblocks = 0
        for q in range(n):
            nblocks = max(nblocks, block[q] + 1)
        rootkey = np.zeros(nblocks, np.int32)
        for q in range(n):
            rootkey[block[q]] = _ck(roots[q], nkey, lkey)
    order, new_id = _number(ql, qlo, qhi, rootkey, block[initial], nblocks, weight, by_guards)
    olev, olo, ohi, newroots = _canonical(ql, qlo, qhi, rootkey[order], new_id)
    accbl = np.zeros(nblocks, np.bool_)
    for q in range(n):
        if acc[q]:
            accbl[block[q]] = True
    final = np.empty(order.shape[0], np.int32)
    nf = 0
    for x in range(order.shape[0]):
        if accbl[order[x]]:
            final[nf] = x
            nf += 1
    return olev, olo, ohi, newroots, final[:nf]


def minimize(lev, lo, hi, roots, acc, initial, merge, weight):
    """``minimize_diagram`` on arrays: ``acc`` (uint8 per state), ``weight`` (int64 per
    level: the weight of its atom in a letter, or None when the levels are in letter order).
    Returns ``(lev, lo, hi, roots, accepting)`` of the minimal automaton."""
    by_guards = weight is not None
    if weight is None:
        weight = np.zeros(1, np.int64)
    return _minimize(lev, lo, hi, roots, acc, initial, merge, weight, by_guards)


def warm_up() -> float:
    """Compile (or load from the cache) the kernels on tiny diagrams; returns the CPU
    seconds it took."""
    t0 = time.process_time()
    _warm_up()
    return time.process_time() - t0


def _warm_up() -> None:
    i32 = np.int32
    lev, lo, hi = np.array([0], i32), np.array([-1], i32), np.array([-2], i32)
    roots = np.array([0, -2], i32)
    dom = np.zeros(2, np.uint8)
    product_pruned((lev, lo, hi, roots), (lev, lo, hi, roots), dom, dom, 1, 10)
    minimize(lev, lo, hi, roots, np.array([0, 1], np.uint8), 0, True, None)
    minimize(lev, lo, hi, roots, np.array([0, 1], np.uint8), 0, True, np.ones(1, np.int64))
