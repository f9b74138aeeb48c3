/* The class code of a brick (kernel brick_class_codes in visibility.cl), read by the adaptive march and by the host
   (render/visibility.cpp, clear_brick_share); compiled as C++ and OpenCL C. */
#ifndef VH_BRICK_CODES_H
#define VH_BRICK_CODES_H

/* Set when every TF entry the brick's value range meets has opacity 0. */
#define VH_BRICK_CLEAR 0x40000000
/* Below it: 1 + the bin of all the brick's samples, or 0 when they can fall in several bins. */
#define VH_BRICK_BIN_MASK 0x3fffffff

#endif /* VH_BRICK_CODES_H */
