// Voxel hashing for the GLIO core: a flat open-addressing voxel set (subsampling) and the local
// map of sec. 2.4 (KISS-ICP's voxel-hash map with at most N points per voxel and removal of far
// voxels), stored contiguously: one fixed-size block of points per voxel, so a nearest-neighbour
// query touches a few cache lines instead of chasing a std::vector per voxel.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace fusion {

// Integer voxel coordinates packed in 64 bits (21 bits per axis, +-2^20 voxels).
inline std::uint64_t PackVoxel(int x, int y, int z) {
  constexpr std::int64_t kOffset = 1 << 20;
  constexpr std::uint64_t kMask = (1u << 21) - 1u;
  return (static_cast<std::uint64_t>(x + kOffset) & kMask) |
         ((static_cast<std::uint64_t>(y + kOffset) & kMask) << 21) |
         ((static_cast<std::uint64_t>(z + kOffset) & kMask) << 42);
}

// floor() for voxel coordinates without a libm call (the build does not assume SSE4.1).
inline int FastFloor(float x) {
  const int i = static_cast<int>(x);
  return i - (static_cast<float>(i) > x ? 1 : 0);
}

inline std::uint64_t HashVoxel(std::uint64_t key) {
  key ^= key >> 31;
  key *= 0x9E3779B97F4A7C15ull;
  return key ^ (key >> 29);
}

// A set of voxel keys reused across scans (no allocation in steady state). Clearing costs the
// number of inserted keys, not the table size.
class VoxelSet {
 public:
  // Empties the set, sized for about `expected_keys` keys (it grows when needed).
  void Reset(std::size_t expected_keys);
  // True if the key was not in the set (and inserts it). Inline: the subsampling loops call it
  // once per point.
  bool Insert(std::uint64_t key) {
    if (2 * (used_.size() + 1) > table_.size()) Grow();
    std::uint64_t slot = HashVoxel(key) & mask_;
    while (true) {
      const std::uint64_t k = table_[slot];
      if (k == key) return false;
      if (k == kEmpty) {
        table_[slot] = key;
        used_.push_back(static_cast<std::uint32_t>(slot));
        return true;
      }
      slot = (slot + 1) & mask_;
    }
  }
  std::size_t size() const { return used_.size(); }

  // A voxel a VoxelSubsampler still has to probe, and the point it would keep. The set holds the
  // subsampler's list of them, so a set reused across scans allocates it once.
  struct Candidate {
    std::uint64_t key;
    std::uint32_t index;
  };
  std::vector<Candidate>& candidates() { return candidates_; }

 private:
  void Grow();
  static constexpr std::uint64_t kEmpty = ~0ull;
  std::vector<std::uint64_t> table_;
  std::vector<std::uint32_t> used_;
  std::uint64_t mask_ = 0;
  std::vector<Candidate> candidates_;
};

// VoxelSubsample one point at a time, for a caller that selects the candidates in its own loop
// (FilterScan: the filter and the subsampling in one pass over the scan, with no list of the
// filtered indices in between; the kept points are the same).
class VoxelSubsampler {
 public:
  // Resets `set` and `indices_out` (sized as in the last use: no allocation in steady state).
  VoxelSubsampler(double voxel_size_m, VoxelSet* set, std::vector<std::uint32_t>* indices_out);
  // Finish() if the caller did not.
  ~VoxelSubsampler() { Finish(); }
  VoxelSubsampler(const VoxelSubsampler&) = delete;
  VoxelSubsampler& operator=(const VoxelSubsampler&) = delete;

  // Offers point i of ring `ring` (0 without rings): kept if the first of its voxel.
  // Consecutive points of a ring (or of the input) mostly share a voxel: a point in the voxel its
  // ring just had is dropped without probing the set. Whether a point's voxel changed follows the
  // scene, not a pattern a branch predictor learns, so it decides by arithmetic whether the
  // candidate list grows, and the set is probed in Finish, over the list, in offer order (the
  // kept points are the same).
  void Offer(std::uint32_t i, const Eigen::Vector3f& p, std::uint16_t ring) {
    const std::uint64_t key =
        PackVoxel(FastFloor(p.x() * inv_), FastFloor(p.y() * inv_), FastFloor(p.z() * inv_));
    std::uint64_t& last = last_key_[ring % kRingSlots];
    const bool fresh = key != last;
    last = key;
    if (count_ == candidates_->size()) candidates_->resize(2 * count_ + 1024);
    (*candidates_)[count_] = {key, i};
    count_ += fresh ? 1 : 0;
  }
  // Probes the set for the candidates; indices_out is complete after it.
  void Finish();

 private:
  // Last voxel per ring (rings beyond the table share entries: still exact, only fewer skips).
  static constexpr std::size_t kRingSlots = 256;
  float inv_;
  VoxelSet* set_;
  std::vector<std::uint32_t>* indices_out_;
  std::vector<VoxelSet::Candidate>* candidates_;
  std::size_t count_ = 0;
  std::uint64_t last_key_[kRingSlots];
};

// KISS-ICP voxel subsampling: the first point of each voxel of size `voxel_size_m` is kept.
// `indices_in` selects the candidate points; kept indices go to `indices_out` (in order).
// With `rings` (one channel per point, e.g. PointCloud::ring) the last voxel of each ring is
// remembered: a ring's consecutive points mostly share a voxel, and a point in the voxel its ring
// just had is dropped without probing the set (the result is the same as without).
void VoxelSubsample(const std::vector<Eigen::Vector3f>& points,
                    const std::vector<std::uint32_t>& indices_in,
                    double voxel_size_m,
                    VoxelSet* set,
                    std::vector<std::uint32_t>* indices_out,
                    const std::vector<std::uint16_t>* rings = nullptr);

// The local map S^W of sec. 2.4.
class VoxelMap {
 public:
  VoxelMap(double voxel_size_m, int max_points_per_voxel);

  // KISS-ICP AddPoints: a point joins its voxel while the voxel has fewer than the maximum and it
  // is at least sqrt(v^2 / N) from the voxel's points (even spread inside the voxel).
  void AddPoints(const std::vector<Eigen::Vector3f>& points_world);
  // KISS-ICP RemovePointsFarFromLocation: drops voxels whose first point is beyond the radius.
  void RemoveFar(const Eigen::Vector3f& origin_world, float max_distance_m);
  void Clear();

  // Nearest map point within `max_distance_m` of q: only the voxels ForEachPointNear visits are
  // probed, squared distances throughout. False if none. Of equally near points, the first in
  // ForEachPointNear's order.
  bool Nearest(const Eigen::Vector3f& q,
               float max_distance_m,
               Eigen::Vector3f* nearest,
               float* distance_sq_m2) const;

  // Calls f(xyz) (a const float[3]) for every point of the voxels that overlap the box q +- r
  // and are not wholly farther than r from q (so every point within r of q): voxels in increasing
  // x, then y, then z cell, points in the order they joined their voxel. Leaving out the box's
  // corner voxels saves a sixth of the hash probes of lo's correspondence lists (standard
  // orchard). A voxel is left out only when its gap to q exceeds r by a thousandth of a voxel,
  // far more than the float rounding of the cell bounds.
  template <class F>
  void ForEachPointNear(const Eigen::Vector3f& q, float r, F&& f) const {
    ForEachVoxelNear(q, r, [&](int voxel) {
      int n = 0;
      const float* block = VoxelPoints(voxel, &n);
      for (int k = 0; k < n; ++k) f(block + 3 * k);
    });
  }
  // The voxels of ForEachPointNear, in its order: f(index) for each (VoxelPoints reads them).
  template <class F>
  void ForEachVoxelNear(const Eigen::Vector3f& q, float r, F&& f) const {
    const float reach = r * inv_voxel_ + 1e-3f;  // in voxels
    const float reach_sq = reach * reach;
    const Eigen::Vector3f c = q * inv_voxel_;  // q in voxels
    const auto gap = [](int cell, float v) {   // of voxel `cell` to coordinate v, in voxels
      const float below = static_cast<float>(cell) - v;
      const float above = v - static_cast<float>(cell + 1);
      return std::max(0.0f, std::max(below, above));
    };
    const int x0 = ToCell(q.x() - r), x1 = ToCell(q.x() + r);
    const int y0 = ToCell(q.y() - r), y1 = ToCell(q.y() + r);
    const int z0 = ToCell(q.z() - r), z1 = ToCell(q.z() + r);
    for (int x = x0; x <= x1; ++x) {
      const float gx = gap(x, c.x());
      const float gx2 = gx * gx;
      for (int y = y0; y <= y1; ++y) {
        const float gy = gap(y, c.y());
        const float gxy2 = gx2 + gy * gy;
        if (gxy2 > reach_sq) continue;
        for (int z = z0; z <= z1; ++z) {
          const float gz = gap(z, c.z());
          if (gxy2 + gz * gz > reach_sq) continue;
          const int idx = FindVoxel(PackVoxel(x, y, z));
          if (idx >= 0) f(idx);
        }
      }
    }
  }
  // Voxel `index`'s points (x, y, z each) in the order they joined it; *n of them.
  const float* VoxelPoints(int index, int* n) const {
    const std::size_t v = static_cast<std::size_t>(index);
    *n = counts_[v];
    return &points_[v * static_cast<std::size_t>(max_points_) * 3];
  }
  // Asks the CPU to load voxel `index`'s count and points into the cache (a hint: no effect on
  // any result), for a caller that knows which voxels it reads next.
  void PrefetchVoxel(int index) const {
    const std::size_t v = static_cast<std::size_t>(index);
    const std::size_t floats = static_cast<std::size_t>(max_points_) * 3;  // max_points_ >= 1
    __builtin_prefetch(&counts_[v]);
    const char* block = reinterpret_cast<const char*>(points_.data() + v * floats);
    const std::size_t bytes = floats * sizeof(float);
    for (std::size_t b = 0; b < bytes; b += 64) __builtin_prefetch(block + b);
    __builtin_prefetch(block + bytes - 1);  // the last line of a block that starts mid-line
  }

  // Mean and covariance of the points of the voxel holding `p` (a map point, e.g. a Nearest
  // result); false if that voxel has fewer than `min_points`.
  bool VoxelStatistics(const Eigen::Vector3f& p,
                       int min_points,
                       Eigen::Vector3d* mean,
                       Eigen::Matrix3d* covariance) const;

  std::size_t NumVoxels() const { return keys_.size(); }
  // Counts the changes of the map's points (AddPoints, RemoveFar, Clear): what was read from it
  // is still its content while the generation is the same.
  std::uint64_t generation() const { return generation_; }
  std::size_t NumPoints() const;
  std::vector<Eigen::Vector3f> Points() const;
  // Bytes held by the map's arrays (its memory bound).
  std::size_t MemoryBytes() const;
  double voxel_size_m() const { return voxel_size_m_; }

 private:
  int FindVoxel(std::uint64_t key) const;
  std::uint64_t FirstSlot(std::uint64_t key) const { return HashVoxel(key) & mask_; }
  void InsertSlot(std::uint64_t key, int index);
  void Rehash(std::size_t capacity);
  int ToCell(float x) const { return FastFloor(x * inv_voxel_); }

  double voxel_size_m_;
  float inv_voxel_;
  int max_points_;
  float min_spacing_sq_;
  std::vector<std::uint64_t> keys_;    // per voxel
  std::vector<std::uint16_t> counts_;  // per voxel
  std::vector<float> points_;          // per voxel: max_points_ x (x, y, z)
  std::vector<std::int32_t> table_;    // open addressing: voxel index or -1
  std::uint64_t mask_ = 0;
  std::uint64_t generation_ = 0;
};

// The map points near each of a list of anchor points, gathered once, so that repeated
// nearest-neighbour queries of points that stay near their anchors (a scan's points over ICP's
// iterations, which move them by the small correction to the prior) scan a short contiguous list
// instead of probing the voxel hash map each time. Nearest() gives exactly VoxelMap::Nearest's
// answer: a map point within d of q lies within d + |q - a| of the anchor a, so while
// |q - a| <= radius - d every candidate is in a's list. A list is ordered by shells of equal
// squared distance to its anchor (kShells of them, each in ForEachPointNear's order), so a query
// stops at the first shell wholly farther from the anchor than the best distance so far plus
// |q - a| (no point of it can be nearer: the triangle inequality); between equally near points
// each point's rank in ForEachPointNear's order decides, as it does for the map. A query that
// has moved further goes to the map, and so does every query of an anchor with more than
// kMaxListPoints map points near it (a wide radius in a dense map), which bounds the lists'
// memory at 13 bytes x kMaxListPoints (and 28 bytes of shell starts) per anchor, and every query
// once the map is another or has changed since the lists were gathered.
class NearbyPoints {
 public:
  static constexpr std::size_t kMaxListPoints = 256;  // ranks fit in a byte

  // Empties the lists (keeping their memory); anchors added next gather the points of `map`
  // (which must outlive the lists) within `radius_m` of them.
  void Reset(const VoxelMap& map, float radius_m);
  // Appends an anchor and the map points within the radius of it (index: the anchors so far).
  void Add(const Eigen::Vector3f& anchor) { AddAll(&anchor, 1); }
  // Add(anchors[0]), ..., Add(anchors[n - 1]), the same lists, but each anchor's voxels are
  // found and prefetched while the previous anchor's points are listed: the gathering waits on
  // memory (a map larger than the cache, about eight voxels per anchor), and this way the loads
  // of one anchor overlap the work of the other.
  void AddAll(const Eigen::Vector3f* anchors, std::size_t n);
  std::size_t size() const { return anchors_.size(); }
  std::size_t listed_points() const { return xyz_.size() / 3; }

  // map.Nearest(q, ...), where q is anchor i moved.
  bool Nearest(const VoxelMap& map,
               std::size_t i,
               const Eigen::Vector3f& q,
               float max_distance_m,
               Eigen::Vector3f* nearest,
               float* distance_sq_m2) const;

 private:
  const VoxelMap* map_ = nullptr;
  std::uint64_t generation_ = 0;  // the map's when the lists were gathered
  float radius_ = 0.0f;
  float keep_ = 0.0f;  // the radius with Add's rounding slack
  float keep_sq_ = 0.0f;
  std::vector<Eigen::Vector3f> anchors_;
  std::vector<std::uint32_t> begin_;  // list of anchor i: xyz_[3 begin_[i], 3 begin_[i + 1])
  std::vector<std::uint8_t> listed_;  // 0: the anchor had too many points near it, no list
  std::vector<float> xyz_;
  // Shell k of a list holds its points with k <= d^2 / shell_d2_ < k + 1 (d to the anchor; the
  // last shell also those beyond). Eight shells: on a surface the nearest point of a query that
  // moved little lies in the first one or two. Over the first 25 s of the standard orchard
  // (callgrind), with the ball of ForEachPointNear and a radius of 1.25 tau, the lists'
  // gathering and search took 3.3 G instructions in mode lo (4.5 G before: whole lists of 1.5 tau
  // in box order) and 1.5 G in lio (1.0 G before): lo's lists hold about 27 points, where shells
  // save, lio's about 2, where they cost.
  static constexpr int kShells = 8;
  float shell_d2_ = 0.0f;
  float inv_shell_d2_ = 0.0f;
  std::vector<std::uint32_t> shell_begin_;  // per anchor: where shells 1 .. kShells - 1 begin
  std::vector<std::uint8_t> rank_;  // per listed point: its place in ForEachPointNear's order
  // Add's candidates before they are put in shells: shell, position.
  struct Candidate {
    int shell;
    const float* p;
  };
  std::vector<Candidate> candidates_;
  std::vector<int> voxels_[2];  // AddAll: the voxels of the anchor being listed and of the next
  void FindVoxels(const Eigen::Vector3f& anchor, std::vector<int>* voxels) const;
  void AddFromVoxels(const Eigen::Vector3f& anchor, const std::vector<int>& voxels);
};

}  // namespace fusion
