// Constants the extraction host code (C++) and the kernels (GLSL) must agree
// on, defined once: plain #defines with literals valid in both languages.
// C++ includes "shaders/kp/kp_extract_layout.h", GLSL "kp_extract_layout.h".
#ifndef KP_EXTRACT_LAYOUT_H
#define KP_EXTRACT_LAYOUT_H

// Invocations per workgroup: the default of the kernels' local_size_x_id = 0
// and what the host specializes it to and divides dispatches by.
#define KP_LOCAL_SIZE 64u

// Frame info word, one per output frame (host/extract/dispatch_plan.h): the
// frame's joints index in the dispatch input and whether it starts or ends
// its sequence.
#define KP_FRAME_STARTS_SEQUENCE 0x40000000u
#define KP_FRAME_ENDS_SEQUENCE 0x80000000u
#define KP_FRAME_INDEX_MASK 0x3FFFFFFFu

#endif
