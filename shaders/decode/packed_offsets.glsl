// The sequence that owns packed row m: the largest s < sequences with
// offsets[s] <= m (empty sequences are skipped, as their successor starts at
// the same row). Needs the buffer `offsets` (uint[sequences + 1]).
uint sequence_of(uint m, uint sequences) {
  uint lo = 0, hi = sequences;  // offsets[lo] <= m < offsets[hi]
  while (hi - lo > 1) {
    uint mid = (lo + hi) / 2;
    if (offsets[mid] <= m) lo = mid; else hi = mid;
  }
  return lo;
}
