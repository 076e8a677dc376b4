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
    h = ((np.uint64(np.int64(a) + _OFF) * _U1) ^ (np.uint64(np.int64(b) + _OFF) * _U2)
         ^ (np.uint64(np.int64(c) + _OFF) * _U3))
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


# counters of a product walk (``cnt``): states, the deciding sink (-1: none yet), nodes,
# memo entries
_NST, _SINK, _NN, _MEMO = 0, 1, 2, 3


@_jit
def _new_state(cnt, pa, pb, p, q, max_states):
    """Number the pair of states ``(p, q)`` (``-1, -1``: the sink); returns
    ``(state, pa, pb)``, state -1 beyond ``max_states``."""
    n = cnt[_NST]
    if n >= max_states:
        return -1, pa, pb
    if n >= pa.shape[0]:
        pa = _grown(pa, n)
        pb = _grown(pb, n)
    pa[n] = p
    pb[n] = q
    cnt[_NST] = n + 1
    return n, pa, pb


@_jit
def _leaf(cnt, pa, pb, smem, u, v, nb, max_states):
    """The leaf of the pair of leaves ``(u, v)`` (numbering its pair of states when new);
    returns ``(ref, pa, pb, smem)``, ref 0 beyond ``max_states``."""
    pk = np.int64(~u) * nb + ~v
    k = _memo_slot(smem, pk)
    if smem[k, 0] == pk:
        return ~np.int32(smem[k, 1]), pa, pb, smem
    s, pa, pb = _new_state(cnt, pa, pb, ~u, ~v, max_states)
    if s < 0:
        return 0, pa, pb, smem
    smem[k, 0] = pk
    smem[k, 1] = s
    if 2 * cnt[_NST] > smem.shape[0]:
        smem = _memo_grown(smem)
    return ~np.int32(s), pa, pb, smem


@_jit
def _node(cnt, olev, olo, ohi, oslots, lev, r0, r1):
    """The node ``(lev, r0, r1)`` of the product (reduced, hash-consed); returns
    ``(ref, olev, olo, ohi, oslots)``."""
    if r0 == r1:
        return r0, olev, olo, ohi, oslots
    s = _slot3(oslots, olev, olo, ohi, lev, r0, r1)
    if oslots[s] >= 0:
        return oslots[s], olev, olo, ohi, oslots
    nn = cnt[_NN]
    if nn >= olev.shape[0]:
        olev = _grown(olev, nn)
        olo = _grown(olo, nn)
        ohi = _grown(ohi, nn)
    olev[nn], olo[nn], ohi[nn] = lev, r0, r1
    oslots[s] = nn
    cnt[_NN] = nn + 1
    if 2 * (nn + 1) > oslots.shape[0]:
        oslots = _reindex3(olev, olo, ohi, nn + 1, 2 * oslots.shape[0])
    return np.int32(nn), olev, olo, ohi, oslots


@_jit
def _split_pair(alev, alo, ahi, blev, blo, bhi, big, u, v):
    """``(level, u0, v0, u1, v1)``: the top level of the pair ``(u, v)`` and its children."""
    lu = alev[u] if u >= 0 else big
    lv = blev[v] if v >= 0 else big
    if lu < lv:
        return lu, alo[u], v, ahi[u], v
    if lv < lu:
        return lv, u, blo[v], u, bhi[v]
    return lu, alo[u], blo[v], ahi[u], bhi[v]


@_jit
def _walk(a, b, doma, domb, big, max_states, top_u, top_v, cnt, out, st, mem, fr):
    """The node of the pair ``(top_u, top_v)``: an apply walk by explicit frames (pair,
    phase 0 new / 1 low child done / 2 both done, level, high child pair, low child's node),
    memoised in ``mem``.  Returns ``(ref, ok, out, st, mem)``; ok False beyond
    ``max_states``."""
    alev, alo, ahi, na = a
    blev, blo, bhi, nb = b
    olev, olo, ohi, oslots = out
    pa, pb, smem = st
    fu, fv, fph, flev, fu1, fv1, fr0 = fr
    width = np.int64(blev.shape[0] + nb + 1)
    off = np.int64(nb) + (na + 1) * width
    fu[0], fv[0], fph[0] = top_u, top_v, 0
    sp = 1
    ret = np.int32(0)
    while sp > 0:
        f = sp - 1
        if fph[f] == 1:
            fr0[f], fph[f] = ret, 2
            fu[sp], fv[sp], fph[sp] = fu1[f], fv1[f], 0
            sp += 1
            continue
        u, v = fu[f], fv[f]
        key = np.int64(u) * width + v + off
        if fph[f] == 2:
            r, olev, olo, ohi, oslots = _node(cnt, olev, olo, ohi, oslots, flev[f], fr0[f], ret)
        else:
            j = _memo_slot(mem, key)
            if mem[j, 0] == key:
                ret = np.int32(mem[j, 1])
                sp -= 1
                continue
            if (u < 0 and doma[~u]) or (v < 0 and domb[~v]):
                if cnt[_SINK] < 0:
                    s, pa, pb = _new_state(cnt, pa, pb, -1, -1, max_states)
                    if s < 0:
                        return ret, False, (olev, olo, ohi, oslots), (pa, pb, smem), mem
                    cnt[_SINK] = s
                r = ~np.int32(cnt[_SINK])
            elif u < 0 and v < 0:
                r, pa, pb, smem = _leaf(cnt, pa, pb, smem, u, v, nb, max_states)
                if r == 0:
                    return ret, False, (olev, olo, ohi, oslots), (pa, pb, smem), mem
            else:
                flev[f], u0, v0, fu1[f], fv1[f] = _split_pair(alev, alo, ahi, blev, blo, bhi,
                                                              big, u, v)
                fph[f] = 1
                fu[sp], fv[sp], fph[sp] = u0, v0, 0
                sp += 1
                continue
        j = _memo_slot(mem, key)
        mem[j, 0], mem[j, 1] = key, r
        cnt[_MEMO] += 1
        if 2 * cnt[_MEMO] > mem.shape[0]:
            mem = _memo_grown(mem)
        ret = r
        sp -= 1
    return ret, True, (olev, olo, ohi, oslots), (pa, pb, smem), mem


@_jit
def _product(alev, alo, ahi, aroots, doma, blev, blo, bhi, broots, domb, big, max_states):
    """``(status, lev, lo, hi, nnodes, roots, pa, pb, nstates)``: the pruned product from the
    pair of initial states (pair ``(-1, -1)``: the sink that decides the operation)."""
    na, nb = aroots.shape[0], broots.shape[0]
    cap = 256
    while cap < 2 * (alev.shape[0] + blev.shape[0] + na + nb):
        cap *= 2
    mem = np.full((cap, 2), -1, np.int64)  # (u, v) -> its node or leaf
    smem = np.full((1 << 10, 2), -1, np.int64)  # pair of states -> state
    cnt = np.zeros(4, np.int64)
    cnt[_SINK] = -1
    pa = np.empty(64, np.int32)
    pb = np.empty(64, np.int32)
    out = (np.empty(1 << 10, np.int32), np.empty(1 << 10, np.int32),
           np.empty(1 << 10, np.int32), np.full(1 << 11, -1, np.int32))
    fr = (np.empty(big + 2, np.int32), np.empty(big + 2, np.int32), np.empty(big + 2, np.int32),
          np.empty(big + 2, np.int32), np.empty(big + 2, np.int32), np.empty(big + 2, np.int32),
          np.empty(big + 2, np.int32))
    if doma[0] or domb[0]:
        s, pa, pb = _new_state(cnt, pa, pb, -1, -1, max_states)
        cnt[_SINK] = s
    else:
        r, pa, pb, smem = _leaf(cnt, pa, pb, smem, -1, -1, nb, max_states)
    roots = np.empty(64, np.int32)
    head = 0
    ok = True
    while head < cnt[_NST]:
        if head >= roots.shape[0]:
            roots = _grown(roots, head)
        if pa[head] < 0:
            roots[head] = ~head
        else:
            r, ok, out, st, mem = _walk((alev, alo, ahi, na), (blev, blo, bhi, nb), doma, domb,
                                        big, max_states, aroots[pa[head]], broots[pb[head]],
                                        cnt, out, (pa, pb, smem), mem, fr)
            pa, pb, smem = st
            if not ok:
                break
            roots[head] = r
        head += 1
    status = 0 if ok else _TOO_MANY
    return (status, out[0], out[1], out[2], cnt[_NN], roots, pa, pb, cnt[_NST])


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
def _partition(block, n):
    """The blocks of ``block`` as segments of one permutation of the states:
    ``(nblocks, bstart, bend, elems, pos, touched, ntouched)``, every nonempty block
    touched."""
    nblocks = 0
    for q in range(n):
        nblocks = max(nblocks, block[q] + 1)
    size = np.zeros(nblocks, np.int32)
    for q in range(n):
        size[block[q]] += 1
    cap = n + 2  # block numbers stay below n + 2: blocks only split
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
    touched = np.empty(cap, np.int32)
    ntouched = 0
    for b in range(nblocks):
        if size[b] > 0:
            touched[ntouched] = b
            ntouched += 1
    return nblocks, bstart, bend, elems, pos, touched, ntouched


@_jit
def _reverse(lev, lo, hi, roots):
    """The reverse edges: node -> parent nodes, state -> nodes with its leaf as a child,
    ref -> states rooted there (nodes, then leaves at ``nn + state``), as CSR pairs."""
    n, nn = roots.shape[0], lev.shape[0]
    m = 0
    for i in range(nn):
        m += (lo[i] >= 0) + (hi[i] >= 0)
    src, dst = np.empty(m, np.int32), np.empty(m, np.int32)
    lsrc, ldst = np.empty(2 * nn - m, np.int32), np.empty(2 * nn - m, np.int32)
    a = c = 0
    for i in range(nn):
        for side in range(2):
            ch = lo[i] if side == 0 else hi[i]
            if ch >= 0:
                src[a], dst[a] = ch, i
                a += 1
            else:
                lsrc[c], ldst[c] = ~ch, i
                c += 1
    rsrc, rdst = np.empty(n, np.int32), np.empty(n, np.int32)
    for q in range(n):
        r = roots[q]
        rsrc[q] = r if r >= 0 else nn + ~r
        rdst[q] = q
    poff, pl = _csr(nn, src, dst)
    loff, ll = _csr(n, lsrc, ldst)
    roff, rl = _csr(nn + n, rsrc, rdst)
    return poff, pl, loff, ll, roff, rl


@_jit
def _relabel_all(lev, lo, hi, nkey, lkey, state, tabs):
    """Set the keys of all nodes from their children's (children first)."""
    tl, tlo, thi, slots = tabs
    for i in range(lev.shape[0]):
        k, tl, tlo, thi, slots = _intern(state, tl, tlo, thi, slots, lev[i],
                                         _ck(lo[i], nkey, lkey), _ck(hi[i], nkey, lkey))
        nkey[i] = k
    return tl, tlo, thi, slots


@_jit
def _mark(stamp, rnd, x, out, count):
    """Append ``x`` to ``out`` unless stamped in round ``rnd``; returns the new count."""
    if stamp[x] != rnd:
        stamp[x] = rnd
        out[count] = x
        count += 1
    return count


@_jit
def _propagate(lev, lo, hi, nkey, lkey, state, tabs, rev, moved, nmoved, rnd, qstamp,
               astamp, heap, affected):
    """The keys of the nodes above the moved states again, children before parents (a
    heap); returns ``(tabs, naff)``: the states whose root may have a new key are
    ``affected[:naff]``."""
    poff, pl, loff, ll, roff, rl = rev
    tl, tlo, thi, slots = tabs
    nn = lev.shape[0]
    naff = hsize = 0
    for i in range(nmoved):
        t = moved[i]
        for k in range(roff[nn + t], roff[nn + t + 1]):
            naff = _mark(astamp, rnd, rl[k], affected, naff)
        for k in range(loff[t], loff[t + 1]):
            if qstamp[ll[k]] != rnd:
                qstamp[ll[k]] = rnd
                _heap_push(heap, hsize, ll[k])
                hsize += 1
    while hsize > 0:
        i = _heap_pop(heap, hsize)
        hsize -= 1
        k, tl, tlo, thi, slots = _intern(state, tl, tlo, thi, slots, lev[i],
                                         _ck(lo[i], nkey, lkey), _ck(hi[i], nkey, lkey))
        if k != nkey[i]:
            nkey[i] = k
            for j in range(roff[i], roff[i + 1]):
                naff = _mark(astamp, rnd, rl[j], affected, naff)
            for j in range(poff[i], poff[i + 1]):
                if qstamp[pl[j]] != rnd:
                    qstamp[pl[j]] = rnd
                    _heap_push(heap, hsize, pl[j])
                    hsize += 1
    return (tl, tlo, thi, slots), naff


@_jit
def _refine(lev, lo, hi, roots, block, nkey, lkey, tabs, state):
    """Refine ``block`` to the coarsest stable partition, keeping the keys of the nodes
    (``nkey``; leaves ``lkey``) and the table ``tabs`` up to date.  A splitting block keeps
    its number for its largest part; when few states moved, only the nodes above them are
    looked at again.  Returns ``(alone, tabs)``: ``alone`` when every state ends alone in
    its block."""
    n, nn = roots.shape[0], lev.shape[0]
    nblocks, bstart, bend, elems, pos, touched, ntouched = _partition(block, n)
    live = ntouched
    sig = np.empty(n, np.int64)
    for q in range(n):
        sig[q] = _ck(roots[q], nkey, lkey)
    tstamp = np.full(n + 2, -1, np.int32)
    moved = np.empty(n, np.int32)
    z = np.zeros(1, np.int32)
    rev = (z, z, z, z, z, z)
    have_rev = False
    qstamp, astamp = np.full(nn, -1, np.int32), np.full(n, -1, np.int32)
    heap, affected = np.empty(nn + 1, np.int32), np.empty(n, np.int32)
    rnd = 0
    while ntouched > 0:
        rnd += 1
        before = nblocks
        nblocks, nmoved = _split(elems, pos, bstart, bend, block, sig, touched, ntouched,
                                 nblocks, moved)
        live += nblocks - before
        if live == n:
            return True, tabs
        for i in range(nmoved):
            lkey[moved[i]] = ~block[moved[i]]
        if n < 256 or 8 * nmoved > n:  # small, or many moved: one pass over all
            tabs = _relabel_all(lev, lo, hi, nkey, lkey, state, tabs)
            for q in range(n):
                affected[q] = q
            naff = n
        else:
            if not have_rev:
                rev = _reverse(lev, lo, hi, roots)
                have_rev = True
            tabs, naff = _propagate(lev, lo, hi, nkey, lkey, state, tabs, rev, moved, nmoved,
                                    rnd, qstamp, astamp, heap, affected)
        ntouched = 0
        for j in range(naff):
            q = affected[j]
            key = _ck(roots[q], nkey, lkey)
            if key != sig[q]:
                sig[q] = key
                ntouched = _mark(tstamp, rnd, block[q], touched, ntouched)
    return False, tabs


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
