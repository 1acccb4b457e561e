// A particle as a message row (src/parallel/particle_records.hpp): whole
// records carry every attribute there and back; a ghost's records carry only
// the attributes of ghost_record_fields() and leave the others NaN, so a pass
// that read one of them from a ghost would give NaN, not another particle's value.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "parallel/ghost_sync.hpp"
#include "parallel/particle_records.hpp"
#include "sim/host_copy.hpp"
#include "test_support.hpp"

using namespace ksph;

namespace {

using Space = Kokkos::DefaultExecutionSpace;
constexpr int kDim = 3;
constexpr int kN = 5;

ParticleSet<kDim, Space> filled_particles() { return test::filled_particles<kDim, Space>(kN); }

// Rows of particles 0..kN-1 unpacked into a copy of ps grown by kN (slots kN..2kN-1).
ParticleSet<kDim, Space> round_trip(const ParticleSet<kDim, Space>& ps, const FieldSet* sent) {
  using Records = ParticleRecords<kDim, Space>;
  RecordBuffer<Space> buf("buf", kN, Records::columns(ps, sent));
  IndexView<Space> idx("idx", kN);
  Kokkos::parallel_for(
      Kokkos::RangePolicy<Space>(0, kN), KOKKOS_LAMBDA(int k) { idx(k) = kN - 1 - k; });  // reversed
  Records::pack(ps, idx, kN, buf, sent);
  ParticleSet<kDim, Space> out;
  out.copy_from(ps);
  out.resize(2 * kN);
  Records::unpack(out, buf, kN, kN, sent);
  return out;
}

}  // namespace

TEST(ParticleRecords, WholeRecordsCarryEveryAttribute) {
  const auto ps = filled_particles();
  EXPECT_EQ((ParticleRecords<kDim, Space>::columns(ps)), 1 + kDim + kScalarCount + 2 * kDim);
  const auto out = round_trip(ps, nullptr);
  const auto ids = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out.ids());
  for (int f = 0; f < kScalarCount; ++f) {
    const auto a = host_scalar(ps, static_cast<Scalar>(f)), b = host_scalar(out, static_cast<Scalar>(f));
    for (int k = 0; k < kN; ++k) EXPECT_EQ(b[kN + k], a[kN - 1 - k]) << kScalarNames[f];
  }
  for (Vector w : {Vector::Position, Vector::Velocity, Vector::Acceleration})
    for (int d = 0; d < kDim; ++d) {
      const auto a = host_component(ps, w, d), b = host_component(out, w, d);
      for (int k = 0; k < kN; ++k) EXPECT_EQ(b[kN + k], a[kN - 1 - k]);
    }
  for (int k = 0; k < kN; ++k) EXPECT_EQ(ids(kN + k), ids(kN - 1 - k));
}

TEST(ParticleRecords, GhostRecordsCarryTheirAttributesAndLeaveTheRestNaN) {
  const auto ps = filled_particles();
  const FieldSet sent = ghost_record_fields();
  // id, position, velocity, mass, h, u, A, time bin, alpha_D
  EXPECT_EQ((ParticleRecords<kDim, Space>::columns(ps, &sent)), 1 + 2 * kDim + 6);
  const auto out = round_trip(ps, &sent);
  for (int f = 0; f < kScalarCount; ++f) {
    const auto s = static_cast<Scalar>(f);
    const auto a = host_scalar(ps, s), b = host_scalar(out, s);
    for (int k = 0; k < kN; ++k) {
      if (sent.has(s))
        EXPECT_EQ(b[kN + k], a[kN - 1 - k]) << kScalarNames[f];
      else
        EXPECT_TRUE(std::isnan(b[kN + k])) << kScalarNames[f];
      EXPECT_EQ(b[k], a[k]) << "the owned particles stay as they were";
    }
  }
  for (int d = 0; d < kDim; ++d) {
    const auto x = host_component(ps, Vector::Position, d), xo = host_component(out, Vector::Position, d);
    const auto v = host_component(ps, Vector::Velocity, d), vo = host_component(out, Vector::Velocity, d);
    const auto ao = host_component(out, Vector::Acceleration, d);
    for (int k = 0; k < kN; ++k) {
      EXPECT_EQ(xo[kN + k], x[kN - 1 - k]);
      EXPECT_EQ(vo[kN + k], v[kN - 1 - k]);
      EXPECT_TRUE(std::isnan(ao[kN + k]));
    }
  }
}

TEST(ParticleRecords, RowsUnpackIntoListedSlots) {
  using Records = ParticleRecords<kDim, Space>;
  const auto ps = filled_particles();
  RecordBuffer<Space> buf("buf", kN, Records::columns(ps));
  IndexView<Space> idx("idx", kN), at("at", kN);
  Kokkos::parallel_for(
      Kokkos::RangePolicy<Space>(0, kN), KOKKOS_LAMBDA(int k) {
        idx(k) = k;
        at(k) = (2 * k) % kN;  // row k into slot 2k mod kN: every slot once (kN odd)
      });
  Records::pack(ps, idx, kN, buf);
  ParticleSet<kDim, Space> out;
  out.copy_from(ps);
  Records::unpack(out, buf, 0, kN, nullptr, at);
  const auto ha = test::to_host(at);
  for (int f = 0; f < kScalarCount; ++f) {
    const auto a = host_scalar(ps, static_cast<Scalar>(f)), b = host_scalar(out, static_cast<Scalar>(f));
    for (int k = 0; k < kN; ++k) EXPECT_EQ(b[ha(k)], a[k]) << kScalarNames[f];
  }
  for (int d = 0; d < kDim; ++d) {
    const auto a = host_component(ps, Vector::Position, d), b = host_component(out, Vector::Position, d);
    for (int k = 0; k < kN; ++k) EXPECT_EQ(b[ha(k)], a[k]);
  }
  const auto ia = host_ids(ps), ib = host_ids(out);
  for (int k = 0; k < kN; ++k) EXPECT_EQ(ib[ha(k)], ia[k]);
}
