// Shared by the runtime test shaders: exercises INCLUDE_DIRS and depfiles.
uint global_index() { return gl_GlobalInvocationID.x; }
