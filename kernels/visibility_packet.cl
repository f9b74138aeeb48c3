/* Visibility-histogram kernel for CPU devices (docs/performance.md, "Packets of rays"): one work-item marches packets
   of 16 parallel rays in lockstep in 16-lane vector types, so the per-sample arithmetic uses the SIMD width that
   PoCL leaves idle in visibility.cl. Every lane does the arithmetic of visibility.cl's march_ray operation by
   operation (double positions, float trilinear, double classification, double accumulation), so the histograms are
   bitwise equal to that kernel's (tests/render/visibility_packet_test.cpp, visibility_packet_axis_test.cpp). Double
   accumulation only. What keeps a step cheap, each bitwise neutral: axis packets (views along x, y or z compute the
   across-axis part once), software pipelining of the gathers, the run log (closed runs stored, added to the histogram
   in batches), for byte voxels the fused value table and, where the host asks for it (VH_GATE, below), the gate:
   steps where each lane is in a clear brick or has final sums take no TF pair, and those where each is also in a
   brick of one bin read no voxel. */
#include "vh_types.h"

#include "vh_rays.h"
#include "vh_sampling.h"

#if !VH_DOUBLE
#error "visibility_packet.cl needs double accumulation (the host selects it only then)"
#endif

/* The gate (docs/performance.md, "Adaptive marching and the count cache"): a step where no lane can change the sums
   takes no TF pair and composites nothing; the sampling, the bins and the runs (the counts) go on. A lane cannot
   change them where its sample lies in a brick clear for the TF (class code of brick_class_codes, visibility.cl: every
   entry the brick's value range meets has opacity 0, so the pair is (0, 1) and compositing it changes no bit) or
   where its sums are final (`done`: T < ert, stopped before its next sample; or, with ert = 0, the stop rule of
   visibility_packet_sums.cl, proven there and in docs/semantics.md: T * fixed_scale < 1/4 and the open run's
   fixed-point value the same at s and s + 5 T, so whichever of the later samples are composited, no bit of the
   histogram changes). The brick of a sample is that of its cell (trilinear) or voxel (nearest): brick j holds the
   range of voxels 8j .. 8j + 8, every voxel such a sample reads. VH_GATE 0: the march without the brick grid. */
#ifndef VH_GATE
#define VH_GATE 0
#endif
#if VH_GATE && !defined(VH_BRICK)
#define VH_BRICK 8 /* cells per brick edge of the brick grid (kernels/brick_grid.cl) */
#endif

#include "vh_brick_codes.h"
#include "vh_packet_lanes.h"
#include "vh_packet_trilinear.h"

/* Fetch ahead in the oblique trilinear march (vh_packet_trilinear.h): integer voxels, without the gate (whose steps
   that only count must not read the volume). */
#if !VH_NEAREST && !VH_GATE && !defined(VH_VOXEL_FLOAT) && !defined(VH_NO_FETCH_AHEAD)
#define VH_FETCH_AHEAD 1
#else
#define VH_FETCH_AHEAD 0
#endif

/* Fused value table (byte voxels with the value table, one TF row per view): the TF pair of every voxel value,
   fused_tf[2 v] and [2 v + 1] = the pair of v's entry, built in local memory once per work-item. A step then gathers
   its TF pair by the voxel value, beside the value class, instead of after it (one level less in the chain of
   dependent gathers). Same doubles, so the histograms do not change. */
#if VH_CLASS_LUT && defined(VH_VOXEL_UCHAR)
#define VH_FUSED_TF 1
#else
#define VH_FUSED_TF 0
#endif

/* Adds the runs of the lanes set in `lanes` (bin, fixed-point sum, count) to the work-item's histogram: the vectors go
   to private arrays once, then each lane is read from them. */
inline void flush_lanes(__local ulong* local_sum, __local uint* local_count, uint lanes, lane_int run_bin,
                        lane_real run_sum, lane_int run_count, double fixed_scale) {
    int bins[16], counts[16];
    ulong sums[16];
    vstore16(run_bin, 0, bins);
    vstore16(run_count, 0, counts);
    vstore16(convert_ulong16(run_sum * fixed_scale + 0.5), 0, sums);
    while (lanes) {
        const int lane = __builtin_ctz(lanes);
        lanes &= lanes - 1;
        const int bin = bins[lane];
        local_sum[bin] += sums[lane];
        local_count[bin] += (uint)counts[lane];
    }
}

/* The run log (AVX-512 only): closed runs are appended to a private log (bin, fixed-point sum, count; the lanes'
   entries compressed with vpcompress in registers, then plain stores) and added to the work-item's histogram only
   when the log fills and at the end of the packet. A step then has no loads that wait on the histogram's stores and
   no data-dependent branch, so the gathers of the next steps overlap it; flushing each step into the histogram (the
   bit loop, whose exit mispredicts) cost ~3/4 of a nearest step on a noisy volume. The same integer adds in another
   order, so the histograms do not change. */
#if VH_GATHER && !defined(VH_NO_RUN_LOG)
#define VH_RUN_LOG 1
#else
#define VH_RUN_LOG 0
#endif
#define VH_RUN_LOG_SIZE 256
#if VH_RUN_LOG
typedef struct {
    int bin[VH_RUN_LOG_SIZE + 16];
    uint count[VH_RUN_LOG_SIZE + 16];
    ulong sum[VH_RUN_LOG_SIZE + 16];
    int size;
} RunLog;

inline void apply_run_log(RunLog* log, __local ulong* local_sum, __local uint* local_count) {
    const int size = log->size;
    for (int i = 0; i < size; ++i) {
        const int bin = log->bin[i];
        local_sum[bin] += log->sum[i];
        local_count[bin] += log->count[i];
    }
    log->size = 0;
}

inline void log_runs(RunLog* log, __local ulong* local_sum, __local uint* local_count, uint lanes, lane_int run_bin,
                     lane_real run_sum, lane_int run_count, double fixed_scale) {
    const ulong16 fixed = convert_ulong16(run_sum * fixed_scale + 0.5);
    const int n = log->size, lo_lanes = popcount(lanes & 0xff);
    vstore16(__builtin_ia32_compresssi512_mask(run_bin, (lane_int)(0), (ushort)lanes), 0, log->bin + n);
    vstore16(as_uint16(__builtin_ia32_compresssi512_mask(run_count, (lane_int)(0), (ushort)lanes)), 0, log->count + n);
    vstore8(as_ulong8(__builtin_ia32_compressdi512_mask(as_long8(fixed.lo), (long8)(0), (uchar)(lanes & 0xff))), 0,
            log->sum + n);
    vstore8(as_ulong8(__builtin_ia32_compressdi512_mask(as_long8(fixed.hi), (long8)(0), (uchar)(lanes >> 8))), 0,
            log->sum + n + lo_lanes);
    log->size = n + popcount(lanes);
    if (log->size > VH_RUN_LOG_SIZE) apply_run_log(log, local_sum, local_count);
}
#define VH_FLUSH_RUNS(LANES) log_runs(&run_log, local_sum, local_count, LANES, run_bin, run_sum, run_count, fixed_scale)
#else
#define VH_FLUSH_RUNS(LANES) flush_lanes(local_sum, local_count, LANES, run_bin, run_sum, run_count, fixed_scale)
#endif

/* The axis a packet runs along (docs/performance.md, "Packets of rays", axis packets): where the rays have no step
   across one axis and every lane starts at the same coordinate along it, every lane samples the same coordinate along
   the axis at step k and its position across the axis never changes, so the across-axis cell, weights and index are
   computed once per packet and only the along-axis part once per step (a scalar for all 16 lanes). */
#define VH_AXIS_NONE 0
#define VH_AXIS_X 1
#define VH_AXIS_Y 2
#define VH_AXIS_Z 3

/* The x-axis word cache: each lane keeps the word of its voxel row that starts at voxel word_x (64-bit words from
   qword gathers where the compiler targets AVX-512, else 32-bit words), so a byte volume gathers once per seven
   cells (three with 32-bit words) and a 16-bit one once per three (one). Integer voxels only. */
#if VH_GATHER
typedef ulong16 lane_word;
#define VH_WORD_BYTES 8
inline lane_word gather_row_words(__global const void* base, lane_int offsets) {
    const long8 lo = __builtin_ia32_gathersiv8di((long8)(0), base, offsets.lo, (uchar)0xff, 1);
    const long8 hi = __builtin_ia32_gathersiv8di((long8)(0), base, offsets.hi, (uchar)0xff, 1);
    return as_ulong16((long16)(lo, hi));
}
#else
typedef uint16 lane_word;
#define VH_WORD_BYTES 4
inline lane_word gather_row_words(__global const void* base, lane_int offsets) {
    return as_uint16(gather_words(base, offsets));
}
#endif
#define VH_WORD_VOXELS (VH_WORD_BYTES / (int)sizeof(VOXEL_T))

#if !defined(VH_VOXEL_FLOAT)
/* The voxel `shift` bits up in each lane's word, as an int (what voxel_int / voxel_pair give for it). */
inline lane_int word_voxel_int(lane_word word, int shift) {
#if defined(VH_VOXEL_UCHAR)
    return convert_int16((word >> shift) & (lane_word)(0xff));
#elif defined(VH_VOXEL_USHORT)
    return convert_int16((word >> shift) & (lane_word)(0xffff));
#elif VH_WORD_BYTES == 8
    return convert_int16(as_long16(word << (48 - shift)) >> 48);
#else
    return as_int16(word << (16 - shift)) >> 16;
#endif
}
#endif

/* The x-interpolated value of row r, as sample_field computes it: mad(wx, c1 - c0, c0) of the voxel and its +x one. */
inline lane_float row_lerp(__global const VOXEL_T* volume, lane_int r, int sx, int count, lane_float wx) {
    lane_float c0, c1;
    voxel_pair(volume, r, sx, count, &c0, &c1);
    return mad(wx, c1 - c0, c0);
}

/* Nearest, axis packets along y or z (VH_NEAREST_ROWS): where the packet is 4 x 4 rays one voxel apart along x
   (each packet row's four lanes read four consecutive voxels; decided once per packet from the lanes' fixed
   across-axis index), a step reads each packet row's voxels with one plain 4-voxel load instead of a 16-lane gather:
   the same voxels, so the same values. row0..row3: the voxel index of lanes 0, 4, 8 and 12 at along-axis index 0. */
#ifndef VH_NEAREST_ROWS
#define VH_NEAREST_ROWS 1
#endif
#if VH_NEAREST_ROWS && VH_PACKET_W == 4 && !defined(VH_VOXEL_FLOAT)
inline bool rows_contiguous(lane_int cell) {
    const lane_int row_start = (lane_int)(cell.s0, cell.s0, cell.s0, cell.s0, cell.s4, cell.s4, cell.s4, cell.s4,
                                          cell.s8, cell.s8, cell.s8, cell.s8, cell.sC, cell.sC, cell.sC, cell.sC);
    return !lane_bits(cell != row_start + (lane_int)(0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3));
}
/* The voxels of the four packet rows starting at voxel indices r0 .. r3, as voxel_int gives them. */
inline lane_int row_voxels(__global const VOXEL_T* volume, int r0, int r1, int r2, int r3) {
    return (lane_int)(convert_int4(vload4(0, volume + r0)), convert_int4(vload4(0, volume + r1)),
                      convert_int4(vload4(0, volume + r2)), convert_int4(vload4(0, volume + r3)));
}
#define VH_ROW_VOXELS 1
#else
#define VH_ROW_VOXELS 0
#endif

/* The entry and bin of a step's sample (from its value class, or by visibility.cl's classification); the run, early
   termination and compositing follow in VH_STEP_END, exactly as in visibility.cl's march_ray. */
#if VH_CLASS_LUT
#define VH_CLASSIFY_STEP(VALUE_CLASS)                                                                              \
    entry = (VALUE_CLASS) & 0xffff;                                                                                \
    bin = ((VALUE_CLASS) >> 16) & 0xffff;
#else
#define VH_CLASSIFY_STEP(F)                                                                                        \
    const lane_float rel = (F) - lo;                                                                               \
    entry = classify_lanes(rel, entry_factor, span, entries - 1);                                                  \
    bin = launch->bin_shift >= 0 ? entry >> launch->bin_shift : classify_lanes(rel, bin_factor, span, bins - 1);
#endif
/* Software pipelining: iteration k samples step k and looks up its TF pair (the gathers' chain: voxel, value class,
   TF pair), then composites step k - 1 from the values held since the iteration before, so the chain of step k
   overlaps the compositing and run bookkeeping of step k - 1 instead of waiting behind it. */
#ifndef VH_PIPELINE
#define VH_PIPELINE 1 /* 0: composite each step right after its lookups */
#endif
#define VH_HOLD_IF(C)                                                                                              \
    if (C) {                                                                                                       \
        held_bin = next_bin;                                                                                       \
        held_alpha = next_alpha;                                                                                   \
        held_keep = next_keep;                                                                                     \
        held_quiet = next_quiet;                                                                                   \
    }
#define VH_PIPELINE_STATE                                                                                          \
    lane_int held_bin = (lane_int)(0), next_bin = (lane_int)(0);                                                   \
    lane_real held_alpha = (lane_real)(0.0), held_keep = (lane_real)(0.0), next_alpha = held_alpha,               \
              next_keep = held_keep;                                                                               \
    bool held_quiet = false, next_quiet = false; /* the gate: step takes no TF pair, composites nothing */

#if VH_GATE
/* Step k is quiet when no lane that samples it needs its TF pair (gate_quiet: lanes whose sample lies in a clear
   brick, set by VH_GATE_AXIS / VH_GATE_CELLS for step k, or whose sums are final). */
#define VH_GATE_STEP next_quiet = !lane_bits((first <= k) & (k <= last) & ~gate_quiet);
/* After a composite, every 8th step (a lane found final later only composites a little longer): the lanes whose sums
   are now final (T < ert; with ert = 0 the stop rule above). */
#define VH_GATE_DONE                                                                                               \
    if ((kc & 7) == 0) {                                                                                           \
        done |= convert_int16(transmittance < ert);                                                                \
        if (ert <= 0.0) {                                                                                          \
            const lane_int tiny = composite & ~done & convert_int16(transmittance * fixed_scale < 0.25);           \
            if (lane_bits(tiny)) {                                                                                 \
                const lane_real run_end = run_sum + 5.0 * transmittance;                                           \
                done |= tiny & convert_int16(convert_ulong16(run_sum * fixed_scale + 0.5) ==                       \
                                             convert_ulong16(run_end * fixed_scale + 0.5));                        \
            }                                                                                                      \
        }                                                                                                          \
        VH_GATE_MASKS                                                                                              \
    }
/* The lanes that need no TF pair at the current step, and those whose bin is also known (their brick's). */
#define VH_GATE_MASKS                                                                                              \
    gate_quiet = gate_clear | done;                                                                                \
    gate_countable = gate_quiet & (gate_bin >= 0);
/* Axis packets: the class codes of the lanes' bricks at along-axis cell (or voxel) index I, read when the brick
   along the axis changes (the bricks across the axis are fixed per packet). */
#define VH_GATE_AXIS(I)                                                                                            \
    {                                                                                                              \
        const int gate_j = min((I) / VH_BRICK, gate_axis_bricks - 1);                                              \
        if (gate_j != gate_brick_j) {                                                                              \
            gate_brick_j = gate_j;                                                                                 \
            VH_GATE_CODES(gather_words(codes, (gate_cell + gate_axis_stride * gate_j) << 2))                       \
        }                                                                                                          \
    }
/* Oblique packets: the class codes of the bricks of the lanes' cells (or voxels) IX, IY, IZ, each step. */
#define VH_GATE_CELLS(IX, IY, IZ)                                                                                  \
    VH_GATE_CODES(gather_words(codes, (min((IX) / VH_BRICK, nb.x - 1) +                                            \
                                       nb.x * (min((IY) / VH_BRICK, nb.y - 1) + nb.y * min((IZ) / VH_BRICK, nb.z - 1)))  \
                                          << 2))
#define VH_GATE_CODES(CODE)                                                                                        \
    {                                                                                                              \
        const lane_int gate_code = (CODE);                                                                         \
        gate_clear = (gate_code & VH_BRICK_CLEAR) != 0;                                                            \
        gate_bin = (gate_code & VH_BRICK_BIN_MASK) - 1;                                                            \
        VH_GATE_MASKS                                                                                              \
    }
/* Counting without sampling (VH_GATE_COUNT): step k needs no sample when every lane that samples it lies in a brick
   of one bin (its samples' bin, gate_bin: the brick's range classifies to one bin) and needs no TF pair there (a
   clear brick or final sums): its bin is the brick's, the TF pair is not needed, so the voxels are not read. The
   caches of the axis packets are keyed by their voxel, cell or plane index, so a step that reads nothing leaves
   them right. */
#ifndef VH_GATE_COUNT
#define VH_GATE_COUNT 1
#endif
#define VH_COUNT_ONLY                                                                                              \
    (VH_GATE_COUNT && !lane_bits((first <= k) & (k <= last) & ~gate_countable))
#define VH_COUNT_STEP                                                                                              \
    entry = (lane_int)(0);                                                                                         \
    bin = gate_bin;                                                                                                \
    sampled -= popcount(lane_bits((first <= k) & (k <= last))); /* not read from the volume */
#else
#define VH_GATE_STEP
#define VH_GATE_DONE
#define VH_GATE_AXIS(I)
#define VH_GATE_CELLS(IX, IY, IZ)
#define VH_COUNT_ONLY 0
#define VH_COUNT_STEP
#endif

/* Step KC's run bookkeeping and compositing, from its bin, TF pair (alpha, keep) and quiet flag (no lane composites:
   the gate), as visibility.cl's march_ray does it; VH_STEP_END and the oblique trilinear fetch-ahead march
   (which composites two steps behind its gathers) both end a step with it. */
#define VH_COMPOSITE_STEP(KC, BIN, ALPHA, KEEP, QUIET)                                                             \
    {                                                                                                              \
        const int kc = (KC);                                                                                       \
        const lane_int active = (first <= kc) & (kc <= last);                                                      \
        const lane_int bin = (BIN);                                                                                \
        const lane_real alpha = (ALPHA), keep = (KEEP);                                                            \
        /* A lane whose bin changes closes its run (visibility.cl: flush_run) and starts a new one. */             \
        const lane_int change = active & (bin != run_bin);                                                         \
        if (lane_bits(change)) {                                                                                   \
            const uint flush = lane_bits(change & (run_bin >= 0));                                                 \
            if (flush) VH_FLUSH_RUNS(flush);                                                                       \
            run_bin = select(run_bin, bin, change);                                                                \
            run_sum = select(run_sum, (lane_real)(0.0), convert_long16(change));                                   \
            run_count = select(run_count, (lane_int)(0), change);                                                  \
        }                                                                                                          \
        run_count -= active; /* active is -1 per counting lane */                                                  \
        lane_int composite = active & live;                                                                        \
        /* early termination, tested before the sample: the lane stops compositing but goes on counting */         \
        const lane_int stopping = composite & convert_int16(transmittance < ert);                                  \
        live &= ~stopping;                                                                                         \
        terminated |= stopping;                                                                                    \
        composite &= ~stopping;                                                                                    \
        if (!(QUIET)) {                                                                                            \
            const long16 composite_wide = convert_long16(composite);                                               \
            composited += popcount(lane_bits(composite & convert_int16((alpha > 0.0) & (transmittance > 0.0))));  \
            run_sum = select(run_sum, run_sum + transmittance * alpha, composite_wide);                            \
            transmittance = select(transmittance, transmittance * keep, composite_wide);                           \
            VH_GATE_DONE                                                                                           \
        }                                                                                                          \
    }

/* The start of iteration k of the sample loop (for (k = k_lo; k <= k_hi + 1; ++k)): sampling of step k follows. */
#define VH_STEP_BEGIN                                                                                              \
    if (k <= k_hi) {                                                                                               \
        const double kk = (double)k + 0.5;                                                                         \
        lane_int entry, bin;

/* The end of iteration k: the TF pair of step k's entry (from its TF row), then step k - 1 composited. */
#define VH_STEP_END                                                                                                \
        {                                                                                                          \
            __global const double* row =                                                                           \
                launch->tf_row_kind == VH_TF_PER_SLICE                                                             \
                    ? (__global const double*)(tf + (size_t)min(k, launch->tf_rows - 1) * entries)                \
                    : tf_row_ptr;                                                                                  \
            next_bin = bin;                                                                                        \
            VH_GATE_STEP                                                                                           \
            if (next_quiet) {                                                                                      \
            } else if (VH_FUSED_TF && fused_tf) {                                                                  \
                next_alpha = gather_local_doubles(fused_tf, fused_pair);                                           \
                next_keep = gather_local_doubles(fused_tf, fused_pair + 1);                                        \
            } else {                                                                                               \
                const lane_int pair = entry << 1;                                                                  \
                next_alpha = gather_doubles(row, pair);                                                            \
                next_keep = gather_doubles(row, pair + 1);                                                         \
            }                                                                                                      \
        }                                                                                                          \
    }                                                                                                              \
    VH_HOLD_IF(!VH_PIPELINE)                                                                                       \
    if (k - VH_PIPELINE >= k_lo && k - VH_PIPELINE <= k_hi)                                                        \
        VH_COMPOSITE_STEP(k - VH_PIPELINE, held_bin, held_alpha, held_keep, held_quiet)                            \
    VH_HOLD_IF(VH_PIPELINE)

/* Nearest, oblique packets (VH_PREFETCH_LANES): prefetch every lane's voxel VH_PREFETCH steps ahead (an oblique
   packet's lanes lie in different rows and slices, so the rows of lanes 0, 4, 8 and 12 miss most of them). */
#ifndef VH_PREFETCH_LANES
#define VH_PREFETCH_LANES 1
#endif
/* Nearest, reads ahead (VH_NEAREST_AHEAD, docs/performance.md, "Nearest sampling: row loads and reads ahead").
   Oblique packets: 2, without the gate, the voxels two steps and the value classes one step ahead; 1 (and always
   with the gate, whose steps counted without sampling read no voxel) the voxels one step ahead. Axis packets without
   the gate: 1 or 2, the next step's voxels and value class one iteration early. 0: no reads ahead. */
#ifndef VH_NEAREST_AHEAD
#define VH_NEAREST_AHEAD 2
#endif
inline void prefetch_lanes(__global const VOXEL_T* volume, lane_int ahead, int count) {
    const lane_int at = clamp(ahead, 0, count - 1);
#define VH_PREFETCH_LANE(s) __builtin_prefetch(volume + at.s);
    VH_PREFETCH_LANE(s0) VH_PREFETCH_LANE(s1) VH_PREFETCH_LANE(s2) VH_PREFETCH_LANE(s3)
    VH_PREFETCH_LANE(s4) VH_PREFETCH_LANE(s5) VH_PREFETCH_LANE(s6) VH_PREFETCH_LANE(s7)
    VH_PREFETCH_LANE(s8) VH_PREFETCH_LANE(s9) VH_PREFETCH_LANE(sA) VH_PREFETCH_LANE(sB)
    VH_PREFETCH_LANE(sC) VH_PREFETCH_LANE(sD) VH_PREFETCH_LANE(sE) VH_PREFETCH_LANE(sF)
#undef VH_PREFETCH_LANE
}

#if VH_NEAREST && VH_CLASS_LUT
/* The voxels of an axis packet's lanes at along-axis index i (nearest, integer voxels): from the x axis's row word
   (read when i leaves it), the packet rows' loads (VH_ROW_VOXELS) or a gather, prefetching VH_PREFETCH steps ahead. */
inline __attribute__((always_inline)) lane_int axis_nearest_voxel(__global const VOXEL_T* volume, lane_int cell,
                                                                  int axis, int axis_stride, int i, int count,
                                                                  int ahead, int row_step, lane_word* word,
                                                                  int* word_x, bool row_loads, int row0, int row1,
                                                                  int row2, int row3) {
    const lane_int index = cell + axis_stride * i;
#if VH_PREFETCH
    if (axis != VH_AXIS_X) prefetch_rows(volume, index + ahead, row_step, count);
#endif
    if (axis == VH_AXIS_X && i >= *word_x && i < *word_x + VH_WORD_VOXELS)
        return word_voxel_int(*word, (i - *word_x) * (int)(8 * sizeof(VOXEL_T)));
    if (axis == VH_AXIS_X && !lane_bits(index > (lane_int)(count - VH_WORD_VOXELS))) {
        *word = gather_row_words(volume, index * (int)sizeof(VOXEL_T));
        *word_x = i;
        return word_voxel_int(*word, 0);
    }
#if VH_ROW_VOXELS
    if (row_loads) {
        const int along = axis_stride * i;
        return row_voxels(volume, row0 + along, row1 + along, row2 + along, row3 + along);
    }
#endif
    return voxel_int(volume, index, count);
}
#endif

/* Marches the 16 rays of the packet whose lane 0 is ray (a0, b0) (lane l: a0 + l % VH_PACKET_W, b0 + l / VH_PACKET_W)
   and adds their runs to the work-item's histogram. */
inline void march_packet(__global const VOXEL_T* volume, __global const real2* tf, __global const ushort2* class_lut,
                         __global const VhView* v, const VhLaunch* launch, int a0, int b0, __local ulong* local_sum,
                         __local uint* local_count, __local ulong* local_extra, __local const double* fused_tf,
                         double fixed_scale, __global const int* brick_codes) {
    const int3 dims = (int3)(launch->dims[0], launch->dims[1], launch->dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    const real3 step = view_vector(v->step, v->step_lo);
    double start_x[16], start_y[16], start_z[16];
    int first_k[16], last_k[16];
    int k_lo, k_hi;
    packet_rays(v, launch, a0, b0, step, upper, start_x, start_y, start_z, first_k, last_k, &k_lo, &k_hi);
    if (k_lo > k_hi) return;
    /* Statistics as visibility.cl keeps them: samples read from the volume (all of them, less those the gate counts
       without sampling) and samples that changed the sums (opacity > 0 on a live ray with T > 0; with the gate, less
       those of rays whose sums were final). */
    ulong sampled = 0, composited = 0;
    for (int l = 0; l < 16; ++l)
        if (first_k[l] <= last_k[l]) sampled += (ulong)(last_k[l] - first_k[l] + 1);
    const lane_real sx0 = vload16(0, start_x), sy0 = vload16(0, start_y), sz0 = vload16(0, start_z);
    const lane_int first = vload16(0, first_k), last = vload16(0, last_k);

    const int bins = launch->bins, entries = launch->entries;
    const float bin_factor = (float)bins, entry_factor = (float)entries;
    const float span = launch->value_span, lo = launch->value_lo;
    const double ert = launch->ert;
    const int tf_row = launch->tf_row_kind == VH_TF_PER_VIEW ? min(v->view_index, launch->tf_rows - 1) : 0;
    __global const double* tf_row_ptr = (__global const double*)(tf + (size_t)tf_row * entries);
    const int count = dims.x * dims.y * dims.z;
    /* index strides of the +1 neighbour along x, y, z (0 on a one-voxel axis) */
    const int sx = dims.x > 1 ? 1 : 0, sy = dims.y > 1 ? dims.x : 0, sz = dims.z > 1 ? dims.x * dims.y : 0;
    const int ahead = prefetch_ahead(step, dims);
    const int axis = step.x == 0.0 && step.y == 0.0 && all(sz0 == (lane_real)(sz0.s0))   ? VH_AXIS_Z
                     : step.x == 0.0 && step.z == 0.0 && all(sy0 == (lane_real)(sy0.s0)) ? VH_AXIS_Y
                     : step.y == 0.0 && step.z == 0.0 && all(sx0 == (lane_real)(sx0.s0)) ? VH_AXIS_X
                                                                                         : VH_AXIS_NONE;
    /* The lanes' positions at step k_lo: across an axis they are those of every step (a zero step adds kk * 0). */
    const double kk_lo = (double)k_lo + 0.5;
    const lane_real cx_lo = sx0 + kk_lo * step.x, cy_lo = sy0 + kk_lo * step.y, cz_lo = sz0 + kk_lo * step.z;
    /* the start and step along the axis, and the index stride of one voxel along it */
    const double axis_start = axis == VH_AXIS_X ? sx0.s0 : axis == VH_AXIS_Y ? sy0.s0 : sz0.s0;
    const double axis_step = axis == VH_AXIS_X ? step.x : axis == VH_AXIS_Y ? step.y : step.z;
    const int axis_dim = axis == VH_AXIS_X ? dims.x : axis == VH_AXIS_Y ? dims.y : dims.z;
    const int axis_stride = axis == VH_AXIS_X ? 1 : axis == VH_AXIS_Y ? dims.x : dims.x * dims.y;

    lane_real transmittance = (lane_real)(1.0), run_sum = (lane_real)(0.0);
    lane_int run_bin = (lane_int)(-1), run_count = (lane_int)(0);
    lane_int live = (lane_int)(-1), terminated = (lane_int)(0);
    VH_PIPELINE_STATE
#if !VH_FUSED_TF
    const lane_int fused_pair = (lane_int)(0);
#endif
#if VH_RUN_LOG
    RunLog run_log;
    run_log.size = 0;
#endif
#if VH_GATE
    const int3 nb = brick_counts(dims);
    __global const int* codes = brick_codes + (size_t)tf_row * ((size_t)nb.x * nb.y * nb.z); /* per-slice: union */
    lane_int done = convert_int16(transmittance < ert), gate_clear = (lane_int)(0), gate_bin = (lane_int)(-1);
    lane_int gate_quiet = done, gate_countable = (lane_int)(0);
    /* axis packets: the lanes' brick across the axis (gate_cell), the bricks along it and their index stride */
    lane_int gate_cell = (lane_int)(0);
    int gate_brick_j = INT_MIN;
    const int gate_axis_bricks = axis == VH_AXIS_X ? nb.x : axis == VH_AXIS_Y ? nb.y : nb.z;
    const int gate_axis_stride = axis == VH_AXIS_X ? 1 : axis == VH_AXIS_Y ? nb.x : nb.x * nb.y;
#define VH_GATE_ACROSS(IX, IY, IZ)                                                                                 \
    gate_cell = (axis == VH_AXIS_X ? (lane_int)(0) : min((IX) / VH_BRICK, nb.x - 1)) +                             \
                nb.x * ((axis == VH_AXIS_Y ? (lane_int)(0) : min((IY) / VH_BRICK, nb.y - 1)) +                     \
                        nb.y * (axis == VH_AXIS_Z ? (lane_int)(0) : min((IZ) / VH_BRICK, nb.z - 1)));
#else
#define VH_GATE_ACROSS(IX, IY, IZ)
#endif

#if VH_NEAREST
    /* nearest_index: c >= -0.5 inside the box, so truncation is floor */
    if (axis != VH_AXIS_NONE) {
        /* index = the lanes' fixed across-axis part + the step's voxel along the axis; a step that stays in the voxel
           reuses the previous step's value (class). Same integer results as the general path. */
        const lane_int ix = clamp(convert_int16(fmax(cx_lo + 0.5, 0.0)), 0, dims.x - 1);
        const lane_int iy = clamp(convert_int16(fmax(cy_lo + 0.5, 0.0)), 0, dims.y - 1);
        const lane_int iz = clamp(convert_int16(fmax(cz_lo + 0.5, 0.0)), 0, dims.z - 1);
        const lane_int cell = (axis == VH_AXIS_X ? (lane_int)(0) : ix) +
                              dims.x * ((axis == VH_AXIS_Y ? (lane_int)(0) : iy) +
                                        dims.y * (axis == VH_AXIS_Z ? (lane_int)(0) : iz));
        VH_GATE_ACROSS(ix, iy, iz)
        int voxel_i = -1;
#if VH_CLASS_LUT
        lane_int value_class = (lane_int)(0), fused_pair = (lane_int)(0);
#if VH_ROW_VOXELS
        const bool row_loads = axis != VH_AXIS_X && rows_contiguous(cell);
        const int row0 = cell.s0, row1 = cell.s4, row2 = cell.s8, row3 = cell.sC;
#define VH_ROW_ARGS row_loads, row0, row1, row2, row3
#else
#define VH_ROW_ARGS false, 0, 0, 0, 0
#endif
        /* x axis: the word of each lane's row that holds voxels word_x .. word_x + VH_WORD_VOXELS - 1 */
        lane_word word = (lane_word)(0);
        int word_x = INT_MIN / 2;
#if VH_NEAREST_AHEAD && !VH_GATE
        /* The value class of the next step's voxels is read one iteration early (iteration k reads step k + 1's
           where it enters another voxel), so its gathers overlap step k's TF pair. Past the last step the index is
           clamped into the volume like every other: reading it is safe, its value is not used. */
        lane_int ahead_class = (lane_int)(0), ahead_fused = (lane_int)(0);
        for (int k = k_lo - 1; k <= k_hi + VH_PIPELINE; ++k) {
            if (k >= k_lo) {
                value_class = ahead_class;
                fused_pair = ahead_fused;
            }
            const double kn = (double)(k + 1) + 0.5;
            const int i_next = clamp((int)fmax(axis_start + kn * axis_step + 0.5, 0.0), 0, axis_dim - 1);
            if (k < k_hi && i_next != voxel_i) {
                voxel_i = i_next;
                const lane_int voxel = axis_nearest_voxel(volume, cell, axis, axis_stride, i_next, count, ahead,
                                                          dims.x, &word, &word_x, VH_ROW_ARGS);
                ahead_class = gather_words(class_lut, (voxel + VH_LUT_OFFSET) << 2);
                ahead_fused = voxel << 1;
            }
            if (k < k_lo) continue;
            VH_STEP_BEGIN
            VH_CLASSIFY_STEP(value_class)
            VH_STEP_END
        }
#else
        for (int k = k_lo; k <= k_hi + VH_PIPELINE; ++k) {
            VH_STEP_BEGIN
            const int i = clamp((int)fmax(axis_start + kk * axis_step + 0.5, 0.0), 0, axis_dim - 1);
            VH_GATE_AXIS(i)
            if (VH_COUNT_ONLY) {
                VH_COUNT_STEP
            } else {
            if (i != voxel_i) {
                voxel_i = i;
                const lane_int voxel = axis_nearest_voxel(volume, cell, axis, axis_stride, i, count, ahead, dims.x,
                                                          &word, &word_x, VH_ROW_ARGS);
                value_class = gather_words(class_lut, (voxel + VH_LUT_OFFSET) << 2);
                fused_pair = voxel << 1;
            }
            VH_CLASSIFY_STEP(value_class)
            }
            VH_STEP_END
        }
#endif
#else
        lane_float f = (lane_float)(0.0f);
        for (int k = k_lo; k <= k_hi + VH_PIPELINE; ++k) {
            VH_STEP_BEGIN
            const int i = clamp((int)fmax(axis_start + kk * axis_step + 0.5, 0.0), 0, axis_dim - 1);
            VH_GATE_AXIS(i)
            if (VH_COUNT_ONLY) {
                VH_COUNT_STEP
            } else {
            if (i != voxel_i) {
                voxel_i = i;
                const lane_int index = cell + axis_stride * i;
#if VH_PREFETCH
                prefetch_rows(volume, index + ahead, dims.x, count);
#endif
                lane_float unused;
                voxel_pair(volume, index, 0, count, &f, &unused);
            }
            VH_CLASSIFY_STEP(f)
            }
            VH_STEP_END
        }
#endif
    } else {
/* The voxel coordinates and index of every lane at step K (the reads ahead; the gate also reads the coordinates). */
#define VH_NEAREST_POSITION(K)                                                                                     \
    {                                                                                                              \
        const double kn = (double)(K) + 0.5;                                                                       \
        const lane_real cx = sx0 + kn * step.x, cy = sy0 + kn * step.y, cz = sz0 + kn * step.z;                   \
        ahead_ix = clamp(convert_int16(fmax(cx + 0.5, 0.0)), 0, dims.x - 1);                                       \
        ahead_iy = clamp(convert_int16(fmax(cy + 0.5, 0.0)), 0, dims.y - 1);                                       \
        ahead_iz = clamp(convert_int16(fmax(cz + 0.5, 0.0)), 0, dims.z - 1);                                       \
        ahead_index = ahead_ix + dims.x * (ahead_iy + dims.y * ahead_iz);                                          \
    }
#if VH_NEAREST_AHEAD >= 2 && !VH_GATE && VH_CLASS_LUT
        /* Two steps ahead: iteration k gathers the voxels of step k + 2 and the value classes of step k + 1 (its
           voxels gathered one iteration before), and takes the TF pair of step k from the value classes gathered one
           iteration before, so no gather of an iteration waits on another of the same iteration. Positions past the
           last step are clamped into the volume like every other, so reading them is safe; their values are not
           used. */
        lane_int ahead_ix, ahead_iy, ahead_iz, ahead_index;
        VH_NEAREST_POSITION(k_lo)
        lane_int voxel0 = voxel_int(volume, ahead_index, count); /* step k */
        lane_int class0 = gather_words(class_lut, (voxel0 + VH_LUT_OFFSET) << 2);
        VH_NEAREST_POSITION(k_lo + 1)
        lane_int voxel1 = voxel_int(volume, ahead_index, count); /* step k + 1 */
        for (int k = k_lo; k <= k_hi + VH_PIPELINE; ++k) {
            VH_STEP_BEGIN
            VH_NEAREST_POSITION(k + 2)
#if VH_PREFETCH && VH_PREFETCH_LANES
            prefetch_lanes(volume, ahead_index + ahead, count);
#elif VH_PREFETCH
            prefetch_rows(volume, ahead_index + ahead, dims.x, count);
#endif
            const lane_int voxel2 = voxel_int(volume, ahead_index, count);
            const lane_int class1 = gather_words(class_lut, (voxel1 + VH_LUT_OFFSET) << 2);
#if VH_FUSED_TF
            const lane_int fused_pair = voxel0 << 1;
#endif
            VH_CLASSIFY_STEP(class0)
            voxel0 = voxel1;
            voxel1 = voxel2;
            class0 = class1;
            VH_STEP_END
        }
#elif VH_NEAREST_AHEAD
        /* The voxel of step k + 1 is gathered in iteration k, before the value class and TF pair of step k, so two
           steps' chains of dependent gathers are in flight (same positions and voxels, so the same values). */
        lane_int ahead_ix, ahead_iy, ahead_iz, ahead_index;
#if VH_CLASS_LUT
        lane_int ahead_voxel = (lane_int)(0);
#else
        lane_float ahead_voxel = (lane_float)(0.0f);
#endif
        bool ahead_read = false; /* ahead_voxel holds the voxel of the step ahead_index is of */
        VH_NEAREST_POSITION(k_lo)
        for (int k = k_lo; k <= k_hi + VH_PIPELINE; ++k) {
            VH_STEP_BEGIN
            const lane_int ix = ahead_ix, iy = ahead_iy, iz = ahead_iz, index = ahead_index;
            const bool have_voxel = ahead_read;
#if VH_CLASS_LUT
            const lane_int voxel_held = ahead_voxel;
#else
            const lane_float voxel_held = ahead_voxel;
#endif
            ahead_read = false;
            if (k < k_hi) VH_NEAREST_POSITION(k + 1)
            VH_GATE_CELLS(ix, iy, iz)
#if VH_FUSED_TF
            lane_int fused_pair = (lane_int)(0);
#endif
            if (VH_COUNT_ONLY) {
                VH_COUNT_STEP
            } else {
#if VH_CLASS_LUT
            const lane_int voxel = have_voxel ? voxel_held : voxel_int(volume, index, count);
#else
            lane_float unused, voxel = voxel_held;
            if (!have_voxel) voxel_pair(volume, index, 0, count, &voxel, &unused);
#endif
            if (k < k_hi) {
#if VH_PREFETCH && VH_PREFETCH_LANES
                prefetch_lanes(volume, ahead_index + ahead, count);
#elif VH_PREFETCH
                prefetch_rows(volume, ahead_index + ahead, dims.x, count);
#endif
#if VH_CLASS_LUT
                ahead_voxel = voxel_int(volume, ahead_index, count);
#else
                voxel_pair(volume, ahead_index, 0, count, &ahead_voxel, &unused);
#endif
                ahead_read = true;
            }
#if VH_CLASS_LUT
#if VH_FUSED_TF
            fused_pair = voxel << 1;
#endif
            const lane_int value_class = gather_words(class_lut, (voxel + VH_LUT_OFFSET) << 2);
            VH_CLASSIFY_STEP(value_class)
#else
            VH_CLASSIFY_STEP(voxel)
#endif
            }
            VH_STEP_END
        }
#else
        for (int k = k_lo; k <= k_hi + VH_PIPELINE; ++k) {
            VH_STEP_BEGIN
            const lane_real cx = sx0 + kk * step.x, cy = sy0 + kk * step.y, cz = sz0 + kk * step.z;
            const lane_int ix = clamp(convert_int16(fmax(cx + 0.5, 0.0)), 0, dims.x - 1);
            const lane_int iy = clamp(convert_int16(fmax(cy + 0.5, 0.0)), 0, dims.y - 1);
            const lane_int iz = clamp(convert_int16(fmax(cz + 0.5, 0.0)), 0, dims.z - 1);
            const lane_int index = ix + dims.x * (iy + dims.y * iz);
            VH_GATE_CELLS(ix, iy, iz)
#if VH_FUSED_TF
            lane_int fused_pair = (lane_int)(0);
#endif
            if (VH_COUNT_ONLY) {
                VH_COUNT_STEP
            } else {
#if VH_PREFETCH && VH_PREFETCH_LANES
            prefetch_lanes(volume, index + ahead, count);
#elif VH_PREFETCH
            prefetch_rows(volume, index + ahead, dims.x, count);
#endif
#if VH_CLASS_LUT
            const lane_int voxel = voxel_int(volume, index, count);
#if VH_FUSED_TF
            fused_pair = voxel << 1;
#endif
            const lane_int value_class = gather_words(class_lut, (voxel + VH_LUT_OFFSET) << 2);
            VH_CLASSIFY_STEP(value_class)
#else
            lane_float f, unused;
            voxel_pair(volume, index, 0, count, &f, &unused);
            VH_CLASSIFY_STEP(f)
#endif
            }
            VH_STEP_END
        }
#endif
#undef VH_NEAREST_POSITION
    }
#else /* trilinear: sample_field */
    const int3 top_cell = max(dims - 2, (int3)(0));
    /* the lanes' clamped coordinates, cells and weights across the axis (fixed along an axis packet) */
    lane_int ix_lo, iy_lo, iz_lo;
    lane_float wx_lo, wy_lo, wz_lo;
    trilinear_cell(cx_lo, cy_lo, cz_lo, dims, top_cell, &ix_lo, &iy_lo, &iz_lo, &wx_lo, &wy_lo, &wz_lo);
    VH_GATE_ACROSS(ix_lo, iy_lo, iz_lo)
    if (axis == VH_AXIS_Z) {
        /* The x-then-y interpolated values of the cell's two z planes are kept: a step that stays in the cell
           gathers nothing, a step into the next cell (either way) gathers the one new plane. */
        const lane_int cell = ix_lo + dims.x * iy_lo;
        int plane_iz = -2;
        lane_float plane0 = (lane_float)(0.0f), plane1 = (lane_float)(0.0f);
#if VH_ROW_LOADS
        /* the rows' words from plain loads where the packet's groups of lanes allow (vh_packet_trilinear.h) */
        const RowLoads rows = row_loads_setup(cell, dims.x * dims.y * top_cell.z + sy + sz, count);
#define VH_ROW_Z(D)                                                                                                \
    (rows.usable ? word_lerp(row_loads_words(volume, &rows, dims.x * dims.y * iz + (D)), sx, wx_lo)                \
                 : row_lerp(volume, base + (D), sx, count, wx_lo))
#else
#define VH_ROW_Z(D) row_lerp(volume, base + (D), sx, count, wx_lo)
#endif
        for (int k = k_lo; k <= k_hi + VH_PIPELINE; ++k) {
            VH_STEP_BEGIN
            const double ccz = clamp(axis_start + kk * axis_step, 0.0, (double)(dims.z - 1));
            const int iz = min((int)ccz, top_cell.z);
            const float wz = (float)(ccz - (double)iz);
            VH_GATE_AXIS(iz)
            if (VH_COUNT_ONLY) {
                VH_COUNT_STEP
            } else {
            if (iz != plane_iz) {
                const lane_int base = cell + dims.x * dims.y * iz;
#if VH_PREFETCH
                prefetch_rows(volume, base + ahead, sy + sz, count);
#endif
                if (iz == plane_iz + 1) {
                    plane0 = plane1;
                } else {
                    const lane_float c00 = VH_ROW_Z(0), c10 = VH_ROW_Z(sy);
                    if (iz == plane_iz - 1) plane1 = plane0;
                    plane0 = mad(wy_lo, c10 - c00, c00);
                }
                if (iz != plane_iz - 1) {
                    const lane_float c01 = VH_ROW_Z(sz), c11 = VH_ROW_Z(sy + sz);
                    plane1 = mad(wy_lo, c11 - c01, c01);
                }
                plane_iz = iz;
            }
            const lane_float f = mad((lane_float)(wz), plane1 - plane0, plane0);
            VH_CLASSIFY_STEP(f)
            }
            VH_STEP_END
        }
#undef VH_ROW_Z
    } else if (axis == VH_AXIS_Y) {
        /* The x-interpolated values of the cell's four rows (y0, y1 at z0 and z1) are kept: a step into the next
           cell along y (either way) moves two of them and gathers the two new rows. */
        const lane_int cell = ix_lo + dims.x * dims.y * iz_lo;
        int line_iy = -2;
        lane_float c00 = (lane_float)(0.0f), c10 = c00, c01 = c00, c11 = c00;
#if VH_ROW_LOADS
        /* the rows' words from plain loads where the packet's groups of lanes allow (vh_packet_trilinear.h) */
        const RowLoads rows = row_loads_setup(cell, dims.x * top_cell.y + sy + sz, count);
#define VH_ROW_Y(D)                                                                                                \
    (rows.usable ? word_lerp(row_loads_words(volume, &rows, dims.x * iy + (D)), sx, wx_lo)                         \
                 : row_lerp(volume, base + (D), sx, count, wx_lo))
#else
#define VH_ROW_Y(D) row_lerp(volume, base + (D), sx, count, wx_lo)
#endif
        for (int k = k_lo; k <= k_hi + VH_PIPELINE; ++k) {
            VH_STEP_BEGIN
            const double ccy = clamp(axis_start + kk * axis_step, 0.0, (double)(dims.y - 1));
            const int iy = min((int)ccy, top_cell.y);
            const float wy = (float)(ccy - (double)iy);
            VH_GATE_AXIS(iy)
            if (VH_COUNT_ONLY) {
                VH_COUNT_STEP
            } else {
            if (iy != line_iy) {
                const lane_int base = cell + dims.x * iy;
#if VH_PREFETCH
                prefetch_rows(volume, base + ahead, sy + sz, count);
#endif
                if (iy == line_iy + 1) {
                    c00 = c10;
                    c01 = c11;
                } else {
                    if (iy == line_iy - 1) {
                        c10 = c00;
                        c11 = c01;
                    }
                    c00 = VH_ROW_Y(0);
                    c01 = VH_ROW_Y(sz);
                }
                if (iy != line_iy - 1) {
                    c10 = VH_ROW_Y(sy);
                    c11 = VH_ROW_Y(sy + sz);
                }
                line_iy = iy;
            }
            const lane_float c0 = mad((lane_float)(wy), c10 - c00, c00), c1 = mad((lane_float)(wy), c11 - c01, c01);
            const lane_float f = mad(wz_lo, c1 - c0, c0);
            VH_CLASSIFY_STEP(f)
            }
            VH_STEP_END
        }
#undef VH_ROW_Y
    } else if (axis == VH_AXIS_X) {
        /* The x weight and cell are one scalar per step; integer voxels come from a cache of each row's word
           (voxels word_x .. word_x + VH_WORD_VOXELS - 1, see lane_word). */
        const lane_int cell = dims.x * (iy_lo + dims.y * iz_lo);
#if !defined(VH_VOXEL_FLOAT)
        lane_word w00 = (lane_word)(0), w10 = w00, w01 = w00, w11 = w00;
        int word_x = INT_MIN / 2;
#endif
        for (int k = k_lo; k <= k_hi + VH_PIPELINE; ++k) {
            VH_STEP_BEGIN
            const double ccx = clamp(axis_start + kk * axis_step, 0.0, (double)(dims.x - 1));
            const int ix = min((int)ccx, top_cell.x);
            const lane_float wx = (lane_float)((float)(ccx - (double)ix));
            VH_GATE_AXIS(ix)
            if (VH_COUNT_ONLY) {
                VH_COUNT_STEP
            } else {
            const lane_int base = cell + ix;
            lane_float c000, c100, c010, c110, c001, c101, c011, c111;
#if !defined(VH_VOXEL_FLOAT)
            if (!(ix >= word_x && ix + sx < word_x + VH_WORD_VOXELS) &&
                !lane_bits(base + (sy + sz) > (lane_int)(count - VH_WORD_VOXELS))) {
                const lane_int offset = base * (int)sizeof(VOXEL_T);
                w00 = gather_row_words(volume, offset);
                w10 = gather_row_words(volume, offset + sy * (int)sizeof(VOXEL_T));
                w01 = gather_row_words(volume, offset + sz * (int)sizeof(VOXEL_T));
                w11 = gather_row_words(volume, offset + (sy + sz) * (int)sizeof(VOXEL_T));
                word_x = ix;
            }
            if (ix >= word_x && ix + sx < word_x + VH_WORD_VOXELS) {
                const int bits = (int)(8 * sizeof(VOXEL_T)), s0 = (ix - word_x) * bits, s1 = (ix + sx - word_x) * bits;
                c000 = convert_float16(word_voxel_int(w00, s0));
                c100 = convert_float16(word_voxel_int(w00, s1));
                c010 = convert_float16(word_voxel_int(w10, s0));
                c110 = convert_float16(word_voxel_int(w10, s1));
                c001 = convert_float16(word_voxel_int(w01, s0));
                c101 = convert_float16(word_voxel_int(w01, s1));
                c011 = convert_float16(word_voxel_int(w11, s0));
                c111 = convert_float16(word_voxel_int(w11, s1));
            } else
#endif
            {
                voxel_pair(volume, base, sx, count, &c000, &c100);
                voxel_pair(volume, base + sy, sx, count, &c010, &c110);
                voxel_pair(volume, base + sz, sx, count, &c001, &c101);
                voxel_pair(volume, base + sy + sz, sx, count, &c011, &c111);
            }
            const lane_float c00 = mad(wx, c100 - c000, c000), c10 = mad(wx, c110 - c010, c010);
            const lane_float c01 = mad(wx, c101 - c001, c001), c11 = mad(wx, c111 - c011, c011);
            const lane_float c0 = mad(wy_lo, c10 - c00, c00), c1 = mad(wy_lo, c11 - c01, c01);
            const lane_float f = mad(wz_lo, c1 - c0, c0);
            VH_CLASSIFY_STEP(f)
            }
            VH_STEP_END
        }
    } else {
#if VH_FETCH_AHEAD
        /* Fetch ahead (vh_packet_trilinear.h), in a pipeline two steps deep: iteration k gathers step k + 1's voxels,
           then step k - 1's TF pair (its entry is known since the iteration before), interpolates and classifies
           step k from the words gathered in the iteration before, and composites step k - 2 (as VH_STEP_END
           composites; no gate here). Every gather's inputs are ready when it issues and its result is used an
           iteration later, so the gathers of neighbouring steps overlap. Same operations per step, so the
           histograms do not change. */
        CellWords next;
        {
            const double kk = (double)k_lo + 0.5;
            trilinear_fetch(volume, sx0 + kk * step.x, sy0 + kk * step.y, sz0 + kk * step.z, dims, top_cell, sy, sz,
                            count, ahead, &next);
        }
        lane_int entry1 = (lane_int)(0), bin1 = (lane_int)(0), bin2 = (lane_int)(0); /* steps k - 1, k - 2 */
        lane_real alpha2 = (lane_real)(0.0), keep2 = (lane_real)(0.0);
        for (int k = k_lo; k <= k_hi + 2; ++k) {
            CellWords cell;
            if (k <= k_hi) {
                cell = next;
                if (k < k_hi) {
                    const double kn = (double)(k + 1) + 0.5;
                    trilinear_fetch(volume, sx0 + kn * step.x, sy0 + kn * step.y, sz0 + kn * step.z, dims, top_cell,
                                    sy, sz, count, ahead, &next);
                }
            }
            lane_real alpha1 = (lane_real)(0.0), keep1 = (lane_real)(0.0);
            if (k - 1 >= k_lo && k - 1 <= k_hi) {
                __global const double* row =
                    launch->tf_row_kind == VH_TF_PER_SLICE
                        ? (__global const double*)(tf + (size_t)min(k - 1, launch->tf_rows - 1) * entries)
                        : tf_row_ptr;
                const lane_int pair = entry1 << 1;
                alpha1 = gather_doubles(row, pair);
                keep1 = gather_doubles(row, pair + 1);
            }
            lane_int entry = (lane_int)(0), bin = (lane_int)(0);
            if (k <= k_hi) {
                const lane_float f = trilinear_finish(&cell, sx);
                VH_CLASSIFY_STEP(f)
            }
            if (k - 2 >= k_lo) VH_COMPOSITE_STEP(k - 2, bin2, alpha2, keep2, false) /* no gate here */
            alpha2 = alpha1;
            keep2 = keep1;
            bin2 = bin1;
            entry1 = entry;
            bin1 = bin;
        }
#else
        for (int k = k_lo; k <= k_hi + VH_PIPELINE; ++k) {
            VH_STEP_BEGIN
            const lane_real cx = sx0 + kk * step.x, cy = sy0 + kk * step.y, cz = sz0 + kk * step.z;
#if VH_GATE
            /* the cell trilinear_lanes samples (the same operations: one computation once inlined) */
            VH_GATE_CELLS(min(convert_int16(clamp(cx, 0.0, (double)(dims.x - 1))), top_cell.x),
                          min(convert_int16(clamp(cy, 0.0, (double)(dims.y - 1))), top_cell.y),
                          min(convert_int16(clamp(cz, 0.0, (double)(dims.z - 1))), top_cell.z))
#endif
            if (VH_COUNT_ONLY) {
                VH_COUNT_STEP
            } else {
            const lane_float f = trilinear_lanes(volume, cx, cy, cz, dims, top_cell, sx, sy, sz, count, ahead);
            VH_CLASSIFY_STEP(f)
            }
            VH_STEP_END
        }
#endif
    }
#endif
    VH_FLUSH_RUNS(lane_bits(run_bin >= 0));
#if VH_RUN_LOG
    apply_run_log(&run_log, local_sum, local_count);
#endif
    for (int l = 0; l < 16; ++l) {
        const ulong ray_opacity = (ulong)((1.0 - transmittance[l]) * fixed_scale + 0.5);
        if (ray_opacity) local_extra[VH_EXTRA_OPACITY] += ray_opacity;
    }
    local_extra[VH_EXTRA_TERMINATED] += popcount(lane_bits(terminated));
    local_extra[VH_EXTRA_SAMPLED] += sampled;
    local_extra[VH_EXTRA_COMPOSITED] += composited;
}

/* Global size (W', H', V) in work-items of one item per group, each marching a VH_TILE_W x VH_TILE_H tile of rays in
   packets of VH_PACKET_W x VH_PACKET_H (the tile a whole number of packets); local histograms hold `bins` entries.
   Arguments and outputs as visibility.cl's visibility_histogram; brick_codes (VH_GATE only) as there: a class code
   per brick and TF row, one union row for per-slice tables. */
__kernel void visibility_histogram_packet(__global const VOXEL_T* volume, __global const real2* tf,
                                          __global const ushort2* class_lut, __global const VhView* views,
                                          const VhLaunch launch, __global ulong* out_sum, __global ulong* out_count,
                                          __global ulong* out_extra,
#if VH_GATE
                                          __global const int* brick_codes,
#endif
                                          __local ulong* local_sum,
                                          __local uint* local_count, __local ulong* local_extra) {
    const int view = get_global_id(2);
    const int bins = launch.bins;
    for (int i = 0; i < bins; ++i) {
        local_sum[i] = 0;
        local_count[i] = 0;
    }
    for (int i = 0; i < VH_EXTRA_COUNT; ++i) local_extra[i] = 0;
    const double fixed_scale = (double)launch.fixed_scale;
    __global const VhView* v = &views[view];
#if VH_FUSED_TF
    __local double fused_store[2 * 256];
    __local const double* fused_tf = 0;
    if (launch.tf_row_kind != VH_TF_PER_SLICE) {
        const int row = launch.tf_row_kind == VH_TF_PER_VIEW ? min(v->view_index, launch.tf_rows - 1) : 0;
        __global const double* pairs = (__global const double*)(tf + (size_t)row * launch.entries);
        for (int value = 0; value < 256; ++value) {
            const int entry = class_lut[value].x;
            fused_store[2 * value] = pairs[2 * entry];
            fused_store[2 * value + 1] = pairs[2 * entry + 1];
        }
        fused_tf = fused_store;
    }
#else
    __local const double* fused_tf = 0;
#endif
#if !VH_GATE
    __global const int* brick_codes = 0;
#endif
    const int a_tile = (int)get_global_id(0) * VH_TILE_W, b_tile = (int)get_global_id(1) * VH_TILE_H;
    for (int pb = 0; pb < VH_TILE_H; pb += VH_PACKET_H)
        for (int pa = 0; pa < VH_TILE_W; pa += VH_PACKET_W)
            if (a_tile + pa < launch.width && b_tile + pb < launch.height)
                march_packet(volume, tf, class_lut, v, &launch, a_tile + pa, b_tile + pb, local_sum, local_count,
                             local_extra, fused_tf, fixed_scale, brick_codes);
    __global ulong* view_sum = out_sum + (size_t)view * bins;
    __global ulong* view_count = out_count + (size_t)view * bins;
    for (int i = 0; i < bins; ++i) {
        if (local_sum[i]) atom_add(&view_sum[i], local_sum[i]);
        if (local_count[i]) atom_add(&view_count[i], (ulong)local_count[i]);
    }
    for (int i = 0; i < VH_EXTRA_COUNT; ++i)
        if (local_extra[i]) atom_add(&out_extra[(size_t)view * VH_EXTRA_COUNT + i], local_extra[i]);
}
