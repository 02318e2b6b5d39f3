// Voxel set, voxel subsampling and the contiguous voxel-hash local map.
// Reference: Vizzo et al., "KISS-ICP: In Defense of Point-to-Point ICP", RA-L 8(2), 2023,
// arXiv:2209.15397 (VoxelHashMap, VoxelDownsample).
#include "fusion/voxel_map.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>

namespace fusion {

void VoxelSet::Reset(std::size_t expected_keys) {
  for (std::uint32_t slot : used_) table_[slot] = kEmpty;
  used_.clear();
  std::size_t capacity = 1024;
  while (capacity < 2 * expected_keys) capacity <<= 1;
  if (capacity > table_.size()) {
    table_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
  }
}

void VoxelSet::Grow() {
  std::vector<std::uint64_t> keys;
  keys.reserve(used_.size());
  for (std::uint32_t slot : used_) keys.push_back(table_[slot]);
  table_.assign(table_.size() * 2, kEmpty);
  mask_ = table_.size() - 1;
  used_.clear();
  for (std::uint64_t k : keys) Insert(k);
}

VoxelSubsampler::VoxelSubsampler(double voxel_size_m,
                                 VoxelSet* set,
                                 std::vector<std::uint32_t>* indices_out)
    : inv_(static_cast<float>(1.0 / voxel_size_m)),
      set_(set),
      indices_out_(indices_out),
      candidates_(&set->candidates()) {
  // Expect about as many voxels as the last call kept (steady state: no growth, no allocation).
  set->Reset(std::max<std::size_t>(indices_out->size(), 1024));
  indices_out->clear();
  std::fill(last_key_, last_key_ + kRingSlots, ~0ull);
}

void VoxelSubsampler::Finish() {
  for (std::size_t k = 0; k < count_; ++k) {
    const VoxelSet::Candidate& c = (*candidates_)[k];
    if (set_->Insert(c.key)) indices_out_->push_back(c.index);
  }
  count_ = 0;
}

void VoxelSubsample(const std::vector<Eigen::Vector3f>& points,
                    const std::vector<std::uint32_t>& indices_in,
                    double voxel_size_m,
                    VoxelSet* set,
                    std::vector<std::uint32_t>* indices_out,
                    const std::vector<std::uint16_t>* rings) {
  VoxelSubsampler subsampler(voxel_size_m, set, indices_out);
  if (rings != nullptr && rings->size() == points.size()) {
    for (std::uint32_t i : indices_in) subsampler.Offer(i, points[i], (*rings)[i]);
  } else {
    for (std::uint32_t i : indices_in) subsampler.Offer(i, points[i], 0);
  }
  subsampler.Finish();
}

VoxelMap::VoxelMap(double voxel_size_m, int max_points_per_voxel)
    : voxel_size_m_(voxel_size_m),
      inv_voxel_(static_cast<float>(1.0 / voxel_size_m)),
      max_points_(max_points_per_voxel),
      min_spacing_sq_(static_cast<float>(voxel_size_m * voxel_size_m / max_points_per_voxel)) {
  Rehash(1 << 16);
}

void VoxelMap::Clear() {
  ++generation_;
  keys_.clear();
  counts_.clear();
  points_.clear();
  std::fill(table_.begin(), table_.end(), -1);
}

int VoxelMap::FindVoxel(std::uint64_t key) const {
  std::uint64_t slot = FirstSlot(key);
  while (true) {
    const std::int32_t idx = table_[slot];
    if (idx < 0) return -1;
    if (keys_[static_cast<std::size_t>(idx)] == key) return idx;
    slot = (slot + 1) & mask_;
  }
}

void VoxelMap::InsertSlot(std::uint64_t key, int index) {
  std::uint64_t slot = FirstSlot(key);
  while (table_[slot] >= 0) slot = (slot + 1) & mask_;
  table_[slot] = index;
}

void VoxelMap::Rehash(std::size_t capacity) {
  table_.assign(capacity, -1);
  mask_ = capacity - 1;
  for (std::size_t i = 0; i < keys_.size(); ++i) InsertSlot(keys_[i], static_cast<int>(i));
}

void VoxelMap::AddPoints(const std::vector<Eigen::Vector3f>& points_world) {
  ++generation_;
  const std::size_t stride = static_cast<std::size_t>(max_points_) * 3;
  // Prefetch hints (no effect on the result): each point's probe, then its voxel, waits on
  // memory in a map larger than the cache, so the table slot of the point kAhead places on, and
  // the voxel of the point kAhead / 2 places on (its slot fetched by then), are loaded now. Each
  // key is computed once, kAhead places on, and kept in a ring until its point is added.
  constexpr std::size_t kAhead = 16;
  std::array<std::uint64_t, kAhead> ring;
  const std::size_t num = points_world.size();
  const auto key_of = [&](std::size_t i) {
    const Eigen::Vector3f& p = points_world[i];
    return PackVoxel(ToCell(p.x()), ToCell(p.y()), ToCell(p.z()));
  };
  for (std::size_t i = 0; i < std::min(kAhead, num); ++i) ring[i] = key_of(i);
  for (std::size_t i = 0; i < num; ++i) {
    const std::uint64_t key = ring[i % kAhead];
    if (i + kAhead < num) {
      ring[i % kAhead] = key_of(i + kAhead);
      __builtin_prefetch(&table_[FirstSlot(ring[i % kAhead])]);
    }
    if (i + kAhead / 2 < num) {
      const std::int32_t near = table_[FirstSlot(ring[(i + kAhead / 2) % kAhead])];
      if (near >= 0) {
        __builtin_prefetch(&keys_[static_cast<std::size_t>(near)]);
        PrefetchVoxel(near);
      }
    }
    const Eigen::Vector3f& p = points_world[i];
    int idx = FindVoxel(key);
    if (idx < 0) {
      // Keep the load factor below 1/2 so probes stay short.
      if (2 * (keys_.size() + 1) > table_.size()) Rehash(table_.size() * 2);
      idx = static_cast<int>(keys_.size());
      keys_.push_back(key);
      counts_.push_back(0);
      points_.resize(points_.size() + stride);
      InsertSlot(key, idx);
    }
    const std::size_t v = static_cast<std::size_t>(idx);
    const int n = counts_[v];
    if (n >= max_points_) continue;
    const float* block = &points_[v * stride];
    bool far_enough = true;
    for (int k = 0; k < n && far_enough; ++k) {
      const float dx = block[3 * k] - p.x();
      const float dy = block[3 * k + 1] - p.y();
      const float dz = block[3 * k + 2] - p.z();
      far_enough = dx * dx + dy * dy + dz * dz >= min_spacing_sq_;
    }
    if (!far_enough) continue;
    float* dst = &points_[v * stride + 3 * static_cast<std::size_t>(n)];
    dst[0] = p.x();
    dst[1] = p.y();
    dst[2] = p.z();
    counts_[v] = static_cast<std::uint16_t>(n + 1);
  }
}

void VoxelMap::RemoveFar(const Eigen::Vector3f& origin, float max_distance_m) {
  const std::size_t stride = static_cast<std::size_t>(max_points_) * 3;
  const float max_sq = max_distance_m * max_distance_m;
  std::size_t out = 0;
  for (std::size_t v = 0; v < keys_.size(); ++v) {
    const float* first = &points_[v * stride];
    const float dx = first[0] - origin.x();
    const float dy = first[1] - origin.y();
    const float dz = first[2] - origin.z();
    if (dx * dx + dy * dy + dz * dz > max_sq) continue;
    if (out != v) {
      keys_[out] = keys_[v];
      counts_[out] = counts_[v];
      std::copy(first, first + stride, &points_[out * stride]);
    }
    ++out;
  }
  if (out == keys_.size()) return;
  ++generation_;
  keys_.resize(out);
  counts_.resize(out);
  points_.resize(out * stride);
  std::size_t capacity = 1 << 16;
  while (capacity < 2 * out + 2) capacity <<= 1;
  Rehash(std::max(capacity, std::min(table_.size(), 4 * capacity)));
}

bool VoxelMap::VoxelStatistics(const Eigen::Vector3f& p,
                               int min_points,
                               Eigen::Vector3d* mean,
                               Eigen::Matrix3d* covariance) const {
  const int idx = FindVoxel(PackVoxel(ToCell(p.x()), ToCell(p.y()), ToCell(p.z())));
  if (idx < 0) return false;
  const std::size_t v = static_cast<std::size_t>(idx);
  const int n = counts_[v];
  if (n < std::max(1, min_points)) return false;
  const float* block = &points_[v * static_cast<std::size_t>(max_points_) * 3];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d q(block[3 * k], block[3 * k + 1], block[3 * k + 2]);
    sum += q;
    outer.noalias() += q * q.transpose();
  }
  *mean = sum / n;
  *covariance = outer / n - *mean * mean->transpose();
  return true;
}

namespace {

// Squared distance of the point xyz p to q, the one expression every search here compares.
inline float SquaredDistance(const float* p, const Eigen::Vector3f& q) {
  const float dx = p[0] - q.x();
  const float dy = p[1] - q.y();
  const float dz = p[2] - q.z();
  return dx * dx + dy * dy + dz * dz;
}

// The nearest of the points offered to it within a distance (the first of equally near ones).
class NearestOf {
 public:
  NearestOf(const Eigen::Vector3f& q, float max_distance_m)
      : q_(q), best_(max_distance_m * max_distance_m) {}
  void Offer(const float* p) {
    const float d2 = SquaredDistance(p, q_);
    if (d2 < best_) {
      best_ = d2;
      best_p_ = p;
    }
  }
  bool Result(Eigen::Vector3f* nearest, float* distance_sq_m2) const {
    if (best_p_ == nullptr) return false;
    *nearest = Eigen::Vector3f(best_p_[0], best_p_[1], best_p_[2]);
    *distance_sq_m2 = best_;
    return true;
  }

 private:
  Eigen::Vector3f q_;
  float best_;
  const float* best_p_ = nullptr;
};

}  // namespace

bool VoxelMap::Nearest(const Eigen::Vector3f& q,
                       float max_distance_m,
                       Eigen::Vector3f* nearest,
                       float* distance_sq_m2) const {
  NearestOf best(q, max_distance_m);
  ForEachPointNear(q, max_distance_m, [&](const float* p) { best.Offer(p); });
  return best.Result(nearest, distance_sq_m2);
}

void NearbyPoints::Reset(const VoxelMap& map, float radius_m) {
  map_ = &map;
  generation_ = map.generation();
  radius_ = radius_m;
  anchors_.clear();
  listed_.clear();
  xyz_.clear();
  shell_begin_.clear();
  rank_.clear();
  begin_.assign(1, 0);
  // A relative slack of 1e-5 (over 1000 float roundings) keeps a point whose distance rounds
  // just above the radius: the exactness argument of the header needs every point within it.
  keep_ = radius_m * (1.0f + 1e-5f);
  keep_sq_ = keep_ * keep_;
  // Shells over the squared keep radius. (At least the smallest normal float: a zero radius, tau
  // 0 with fusion.range_noise_m 0, lists only points at the anchor, all in shell 0, with no
  // 0 x infinity in Add.)
  shell_d2_ = std::max(keep_sq_ / static_cast<float>(kShells), FLT_MIN);
  inv_shell_d2_ = 1.0f / shell_d2_;
}

void NearbyPoints::AddAll(const Eigen::Vector3f* anchors, std::size_t n) {
  if (n == 0) return;
  FindVoxels(anchors[0], &voxels_[0]);
  for (std::size_t k = 0; k < n; ++k) {
    if (k + 1 < n) FindVoxels(anchors[k + 1], &voxels_[(k + 1) & 1]);
    AddFromVoxels(anchors[k], voxels_[k & 1]);
  }
}

void NearbyPoints::FindVoxels(const Eigen::Vector3f& anchor, std::vector<int>* voxels) const {
  voxels->clear();
  map_->ForEachVoxelNear(anchor, keep_, [&](int v) {
    map_->PrefetchVoxel(v);
    voxels->push_back(v);
  });
}

void NearbyPoints::AddFromVoxels(const Eigen::Vector3f& anchor, const std::vector<int>& voxels) {
  candidates_.clear();
  bool listed = true;
  for (int v : voxels) {
    int n = 0;
    const float* block = map_->VoxelPoints(v, &n);
    for (int k = 0; k < n && listed; ++k) {
      const float* p = block + 3 * k;
      const float d2 = SquaredDistance(p, anchor);
      if (d2 > keep_sq_) continue;
      if (candidates_.size() == kMaxListPoints) {
        listed = false;
        break;
      }
      candidates_.push_back({std::min(kShells - 1, static_cast<int>(d2 * inv_shell_d2_)), p});
    }
    if (!listed) break;
  }
  // Counting sort by shell (stable: each shell keeps ForEachPointNear's order).
  std::array<std::uint32_t, kShells + 1> start{};
  if (listed) {
    for (const Candidate& c : candidates_) ++start[static_cast<std::size_t>(c.shell) + 1];
  }
  for (int k = 0; k < kShells; ++k) start[k + 1] += start[k];
  const std::uint32_t base = begin_.back();
  for (int k = 1; k < kShells; ++k) shell_begin_.push_back(base + start[k]);
  if (listed) {
    xyz_.resize(3 * (static_cast<std::size_t>(base) + candidates_.size()));
    rank_.resize(static_cast<std::size_t>(base) + candidates_.size());
    // A candidate's index is its rank (below kMaxListPoints: a byte).
    for (std::size_t rank = 0; rank < candidates_.size(); ++rank) {
      const Candidate& c = candidates_[rank];
      const std::size_t at = base + start[static_cast<std::size_t>(c.shell)]++;
      std::copy(c.p, c.p + 3, &xyz_[3 * at]);
      rank_[at] = static_cast<std::uint8_t>(rank);
    }
  }
  anchors_.push_back(anchor);
  listed_.push_back(listed ? 1 : 0);
  begin_.push_back(static_cast<std::uint32_t>(rank_.size()));
}

bool NearbyPoints::Nearest(const VoxelMap& map,
                           std::size_t i,
                           const Eigen::Vector3f& q,
                           float max_distance_m,
                           Eigen::Vector3f* nearest,
                           float* distance_sq_m2) const {
  const float reach = radius_ - max_distance_m;
  if (&map != map_ || map.generation() != generation_ || i >= anchors_.size() || listed_[i] == 0 ||
      reach < 0.0f) {
    return map.Nearest(q, max_distance_m, nearest, distance_sq_m2);
  }
  const float moved_sq = (q - anchors_[i]).squaredNorm();
  if (moved_sq > reach * reach) return map.Nearest(q, max_distance_m, nearest, distance_sq_m2);
  // A point farther than `bound` from the anchor is farther than the best from q. The slack, a
  // ten-thousandth of the radius, covers the float rounding of the distances and of the shells'
  // bounds (about 1e-7 of them): a point left out is farther by more than its rounding, so the
  // map's search would not take it either.
  const float moved = std::sqrt(moved_sq);
  const float slack = 1e-4f * radius_;
  float best_d2 = max_distance_m * max_distance_m;
  float bound = max_distance_m + moved + slack;
  const std::uint32_t end = begin_[i + 1];
  std::uint32_t best = end;
  const std::uint32_t* shells = &shell_begin_[static_cast<std::size_t>(kShells - 1) * i];
  std::uint32_t k = begin_[i];
  for (int s = 0; s < kShells && k < end; ++s) {
    // Shell s lies at squared distances of at least s shell_d2_ from the anchor.
    if (static_cast<float>(s) * shell_d2_ > bound * bound) break;
    const std::uint32_t shell_end = s + 1 < kShells ? shells[s] : end;
    for (; k < shell_end; ++k) {
      const float d2 = SquaredDistance(&xyz_[3 * k], q);
      // The map's search keeps the first of equally near points in its order: the lower rank.
      if (d2 < best_d2 || (d2 == best_d2 && best != end && rank_[k] < rank_[best])) {
        best_d2 = d2;
        best = k;
        bound = std::sqrt(d2) + moved + slack;
      }
    }
  }
  if (best == end) return false;
  *nearest = Eigen::Vector3f(xyz_[3 * best], xyz_[3 * best + 1], xyz_[3 * best + 2]);
  *distance_sq_m2 = best_d2;
  return true;
}

std::size_t VoxelMap::NumPoints() const {
  std::size_t n = 0;
  for (std::uint16_t c : counts_) n += c;
  return n;
}

std::vector<Eigen::Vector3f> VoxelMap::Points() const {
  const std::size_t stride = static_cast<std::size_t>(max_points_) * 3;
  std::vector<Eigen::Vector3f> out;
  out.reserve(NumPoints());
  for (std::size_t v = 0; v < keys_.size(); ++v) {
    for (int k = 0; k < counts_[v]; ++k) {
      const float* p = &points_[v * stride + 3 * static_cast<std::size_t>(k)];
      out.emplace_back(p[0], p[1], p[2]);
    }
  }
  return out;
}

std::size_t VoxelMap::MemoryBytes() const {
  return keys_.capacity() * sizeof(std::uint64_t) + counts_.capacity() * sizeof(std::uint16_t) +
         points_.capacity() * sizeof(float) + table_.capacity() * sizeof(std::int32_t);
}

}  // namespace fusion
