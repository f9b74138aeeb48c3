/* Trilinear sampling of the packet kernel's fast paths (visibility_packet.cl; docs/performance.md, "Trilinear speed"):
   the oblique march's fetch ahead (trilinear_lanes split in two, trilinear_fetch / trilinear_finish, so a step's voxel
   gathers are issued an iteration before the lerps that read them) and the axis packets' row loads (RowLoads: row
   words from plain loads and word permutes instead of gathers). Same operations on the same values as trilinear_lanes
   and row_lerp (vh_packet_lanes.h, visibility_packet.cl), so the histograms do not change. Integer voxels (u8, u16,
   i16): each row's voxel and its +x neighbour come from one 32-bit word. Needs vh_packet_lanes.h. */
#ifndef VH_PACKET_TRILINEAR_H
#define VH_PACKET_TRILINEAR_H

#if !defined(VH_VOXEL_FLOAT)
/* The words of a cell's four rows (r = base, base + sy, base + sz, base + sy + sz): voxel r in the low bits and r + 1
   above it, as voxel_pair's `first`. */
typedef struct {
    lane_int w00, w10, w01, w11;
    lane_float wx, wy, wz;
} CellWords;

/* voxel_pair's `first` of row r: the word at r, or at the volume's last word shifted down to voxel r. */
inline lane_int row_word_clamped(__global const VOXEL_T* volume, lane_int r, int count) {
    const lane_int at = min(r, (lane_int)(count - (int)(4 / sizeof(VOXEL_T))));
    return gather_words(volume, at * (int)sizeof(VOXEL_T)) >> ((r - at) * (int)(8 * sizeof(VOXEL_T)));
}

/* trilinear_lanes' cell, weights and prefetch at (cx, cy, cz), and the gathers of its four rows' words. A cell whose
   rows all end a whole word before the volume's end needs no shift (the common case: one compare per step). */
inline __attribute__((always_inline)) void trilinear_fetch(__global const VOXEL_T* volume, lane_real cx, lane_real cy,
                                                           lane_real cz, int3 dims, int3 top_cell, int sy, int sz,
                                                           int count, int ahead, CellWords* out) {
    lane_int ix, iy, iz;
    trilinear_cell(cx, cy, cz, dims, top_cell, &ix, &iy, &iz, &out->wx, &out->wy, &out->wz);
    const lane_int base = ix + dims.x * (iy + dims.y * iz);
#if VH_PREFETCH
    prefetch_rows(volume, base + ahead, sy + sz, count);
#endif
    if (!lane_bits(base + (sy + sz) > (lane_int)(count - (int)(4 / sizeof(VOXEL_T))))) {
        const lane_int offset = base * (int)sizeof(VOXEL_T);
        out->w00 = gather_words(volume, offset);
        out->w10 = gather_words(volume, offset + sy * (int)sizeof(VOXEL_T));
        out->w01 = gather_words(volume, offset + sz * (int)sizeof(VOXEL_T));
        out->w11 = gather_words(volume, offset + (sy + sz) * (int)sizeof(VOXEL_T));
    } else {
        out->w00 = row_word_clamped(volume, base, count);
        out->w10 = row_word_clamped(volume, base + sy, count);
        out->w01 = row_word_clamped(volume, base + sz, count);
        out->w11 = row_word_clamped(volume, base + sy + sz, count);
    }
}

/* The voxel r (low) and r + sx (high, or r again on a one-voxel x axis) of a row word, as voxel_pair converts them. */
inline void word_pair(lane_int first, int sx, lane_float* c0, lane_float* c1) {
#if defined(VH_VOXEL_UCHAR)
    *c0 = convert_float16(first & 0xff);
    *c1 = sx ? convert_float16((first >> 8) & 0xff) : *c0;
#elif defined(VH_VOXEL_USHORT)
    *c0 = convert_float16(first & 0xffff);
    *c1 = sx ? convert_float16((first >> 16) & 0xffff) : *c0;
#else /* short */
    *c0 = convert_float16((first << 16) >> 16);
    *c1 = sx ? convert_float16(first >> 16) : *c0;
#endif
}

/* trilinear_lanes' interpolation of the fetched cell. */
inline __attribute__((always_inline)) lane_float trilinear_finish(const CellWords* cell, int sx) {
    lane_float c000, c100, c010, c110, c001, c101, c011, c111;
    word_pair(cell->w00, sx, &c000, &c100);
    word_pair(cell->w10, sx, &c010, &c110);
    word_pair(cell->w01, sx, &c001, &c101);
    word_pair(cell->w11, sx, &c011, &c111);
    const lane_float wx = cell->wx, wy = cell->wy, wz = cell->wz;
    const lane_float c00 = mad(wx, c100 - c000, c000), c10 = mad(wx, c110 - c010, c010);
    const lane_float c01 = mad(wx, c101 - c001, c001), c11 = mad(wx, c111 - c011, c011);
    const lane_float c0 = mad(wy, c10 - c00, c00), c1 = mad(wy, c11 - c01, c01);
    return mad(wz, c1 - c0, c0);
}


/* row_lerp of a row word. */
inline lane_float word_lerp(lane_int word, int sx, lane_float wx) {
    lane_float c0, c1;
    word_pair(word, sx, &c0, &c1);
    return mad(wx, c1 - c0, c0);
}

/* Row loads of the axis packets (AVX-512 BW): where each group of four lanes (lanes 4g .. 4g + 3) reads its row words
   within one 64-byte window, a step's 16 row words come from four plain loads (one per group) and two word permutes
   instead of a 16-lane gather (~13 cycles each on this CPU, docs/performance.md, "Trilinear speed"). The lanes read
   the same voxel pairs as voxel_pair (row_word_clamped's value: the volume's last word is never read, see
   row_loads_setup), so the histograms do not change. */
#if defined(__AVX512BW__) && VH_GATHER && !defined(VH_NO_ROW_LOADS)
#define VH_ROW_LOADS 1
typedef short vh_short32 __attribute__((ext_vector_type(32)));
typedef struct {
    int at[4];         /* the first voxel index of each group's window, before the step's offset */
    vh_short32 index;  /* word permute: lane l's two words from its group's window (groups 0, 2: first source) */
    lane_int shift;    /* bytes: 8 where the lane's voxel pair starts at an odd byte of its window */
    bool usable;       /* every group in its window and every window inside the volume over the march */
} RowLoads;

/* The row loads of lanes whose row word is at voxel index cell + offset, for offsets up to max_offset (>= 0). */
inline RowLoads row_loads_setup(lane_int cell, int max_offset, int count) {
    RowLoads r;
    int c[16];
    vstore16(cell, 0, c);
    const int window = 64 / (int)sizeof(VOXEL_T); /* voxels in 64 bytes */
    r.usable = true;
    for (int g = 0; g < 4; ++g) {
        int lo = c[4 * g], hi = c[4 * g];
        for (int i = 1; i < 4; ++i) {
            lo = min(lo, c[4 * g + i]);
            hi = max(hi, c[4 * g + i]);
        }
        r.at[g] = lo;
        /* the pair at hi (and its word's neighbour word for bytes) inside the window; the window inside the volume */
        r.usable &= lo >= 0 && hi - lo <= window - 3 && lo + max_offset <= count - window;
    }
    const lane_int lane = (lane_int)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    const lane_int group_at = (lane_int)(r.at[0], r.at[0], r.at[0], r.at[0], r.at[1], r.at[1], r.at[1], r.at[1], r.at[2],
                                         r.at[2], r.at[2], r.at[2], r.at[3], r.at[3], r.at[3], r.at[3]);
    const lane_int voxel = cell - group_at; /* voxels into the window */
#if defined(VH_VOXEL_UCHAR)
    const lane_int word = voxel >> 1;
    r.shift = (voxel & 1) << 3;
#else
    const lane_int word = voxel;
    r.shift = (lane_int)(0);
#endif
    const lane_int first = word + ((lane >> 2) & 1) * 32; /* the second source for groups 1 and 3 */
    r.index = __builtin_astype(first | ((first + 1) << 16), vh_short32);
    return r;
}

/* The 16 lanes' row words at voxel index cell + offset (row_loads_setup's cell; r.usable). */
inline lane_int row_loads_words(__global const VOXEL_T* volume, const RowLoads* r, int offset) {
    __global const VOXEL_T* p = volume + offset;
    const lane_int l0 = __builtin_ia32_loaddqusi512_mask((__global const int*)(p + r->at[0]), (lane_int)(0), (ushort)0xffff);
    const lane_int l1 = __builtin_ia32_loaddqusi512_mask((__global const int*)(p + r->at[1]), (lane_int)(0), (ushort)0xffff);
    const lane_int l2 = __builtin_ia32_loaddqusi512_mask((__global const int*)(p + r->at[2]), (lane_int)(0), (ushort)0xffff);
    const lane_int l3 = __builtin_ia32_loaddqusi512_mask((__global const int*)(p + r->at[3]), (lane_int)(0), (ushort)0xffff);
    const lane_int t01 = __builtin_astype(__builtin_ia32_vpermi2varhi512(__builtin_astype(l0, vh_short32), r->index,
                                                                         __builtin_astype(l1, vh_short32)), lane_int);
    const lane_int t23 = __builtin_astype(__builtin_ia32_vpermi2varhi512(__builtin_astype(l2, vh_short32), r->index,
                                                                         __builtin_astype(l3, vh_short32)), lane_int);
    const lane_int words = select(t01, t23, (lane_int)(0, 0, 0, 0, 0, 0, 0, 0, -1, -1, -1, -1, -1, -1, -1, -1));
#if defined(VH_VOXEL_UCHAR)
    return words >> r->shift;
#else
    return words;
#endif
}
#else
#define VH_ROW_LOADS 0
#endif
#endif

#endif /* VH_PACKET_TRILINEAR_H */
