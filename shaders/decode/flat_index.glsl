// The invocation's index in a dispatch that spreads its items over x and y
// workgroups (host/decode/ops/item_dispatch.cpp): x alone holds at most
// maxComputeWorkGroupCount[0] groups.
uint flat_index() {
  return gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x;
}
