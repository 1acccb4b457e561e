// Scene-file validation: every malformed input is a SceneError that names the
// file, the line and the key, and says what was expected.
#include <gtest/gtest.h>

#include <string>

#include "scene/registry.hpp"

namespace ksph {
namespace {

const char* kSod = R"(
[scene]
kind = "shock_tube"
dimension = 1

[initial]
left = { rho = 1.0, v = 0.0, P = 1.0 }
right = { rho = 0.125, v = 0.0, P = 0.1 }
n_left = 100

[physics]
gamma = 1.4

[time]
end = 0.2
)";

// Builds the scene the way `ksph check` does; returns the error text ("" if none).
std::string check(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    SceneDoc doc = SceneDoc::from_string(text, "test.toml");
    for (const auto& s : sets) doc.set(s);
    Scene scene = read_scene(doc, "test");
    const SceneKind& kind = find_scene_kind(doc, scene.kind);
    if (scene.dim == 1) kind.generator<1>()(doc, scene);
    if (scene.dim == 2) kind.generator<2>()(doc, scene);
    if (scene.dim == 3) kind.generator<3>()(doc, scene);
    doc.check_all_used();
    scene.physics.validate();
    return "";
  } catch (const SceneError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a SceneError: ") + e.what();
  }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return p == std::string::npos ? s : s.replace(p, from.size(), to);
}

void expect_error(const std::string& err, const std::string& where, const std::string& what) {
  EXPECT_NE(err.find(where), std::string::npos) << "expected '" << where << "' in: " << err;
  EXPECT_NE(err.find(what), std::string::npos) << "expected '" << what << "' in: " << err;
}

TEST(SceneValidation, TheReferenceSceneIsValid) { EXPECT_EQ(check(kSod), ""); }

TEST(SceneValidation, TypoIsAnUnknownKeyWithSuggestion) {
  expect_error(check(replace(kSod, "gamma = 1.4", "gama = 1.4")),
               "test.toml:12:", "unknown key 'physics.gama'; did you mean 'physics.gamma'?");
  expect_error(check(replace(kSod, "n_left = 100", "nleft = 100")),
               "test.toml:9:", "did you mean 'initial.n_left'");
  expect_error(check(kSod + std::string("\n[outptu]\ndir = \"x\"\n")),
               "test.toml:17:", "unknown key 'outptu'");
}

TEST(SceneValidation, WrongTypes) {
  expect_error(check(replace(kSod, "gamma = 1.4", "gamma = \"1.4\"")),
               "test.toml:12:", "key 'physics.gamma': expected a number, got string");
  expect_error(check(replace(kSod, "n_left = 100", "n_left = 100.5")),
               "test.toml:9:", "key 'initial.n_left': expected an integer");
  expect_error(check(replace(kSod, "dimension = 1", "dimension = true")),
               "test.toml:4:", "key 'scene.dimension': expected an integer");
  expect_error(check(replace(kSod, "kind = \"shock_tube\"", "kind = \"shock\"")), "test.toml",
               "unknown kind 'shock'");
}

TEST(SceneValidation, ImpossibleValues) {
  expect_error(check(replace(kSod, "gamma = 1.4", "gamma = 1.0")),
               "test.toml:12:", "key 'physics.gamma': expected a number > 1");
  expect_error(check(replace(kSod, "rho = 0.125", "rho = -0.125")),
               "test.toml:8:", "key 'initial.right.rho': expected a number > 0");
  expect_error(check(replace(kSod, "P = 1.0", "P = -1.0")), "test.toml:7:", "key 'initial.left.P'");
  expect_error(check(replace(kSod, "n_left = 100", "n_left = 0")),
               "test.toml:9:", "key 'initial.n_left': expected an integer >= 1");
  expect_error(check(replace(kSod, "end = 0.2", "end = 0.0")), "test.toml:15:", "key 'time.end'");
  expect_error(check(replace(kSod, "end = 0.2", "end = -1")), "test.toml:15:", "key 'time.end'");
  expect_error(check(replace(kSod, "n_left = 100", "n_left = 100\nx_range = [1.0, 1.0]")), "test.toml",
               "key 'initial.x_range'");
  expect_error(
      check(replace(kSod, "[time]", "[physics.viscosity]\nalpha_min = 0.5\nalpha_max = 0.2\n[time]")),
      "test.toml", "key 'physics.viscosity.alpha_max'");
}

TEST(SceneValidation, BoxExtentMustBePositive) {
  const std::string gresho = R"([scene]
kind = "gresho_vortex"
dimension = 2
[box]
lo = [0.0, 0.0]
hi = [1.0, 0.0]
[time]
end = 0.1
)";
  expect_error(check(gresho), "test.toml", "box extent > 0");
  EXPECT_EQ(check(replace(gresho, "hi = [1.0, 0.0]", "hi = [1.0, 1.0]")), "");
  expect_error(check(replace(gresho, "dimension = 2", "dimension = 3")), "test.toml", "two-dimensional");
}

TEST(SceneValidation, SyntaxErrorsTruncatedFilesAndJunk) {
  expect_error(check("[scene]\nkind = \"shock_tube\n"), "test.toml:2:", "TOML syntax error");
  const std::string sod(kSod);
  expect_error(check(sod.substr(0, sod.find("P = 0.1") + 3)), "test.toml:8:", "TOML syntax error");
  expect_error(check(std::string("\x7f"
                                 "ELF\x02\x01\x01\0\0\0",
                                 10)),
               "test.toml", "not a text file");
  expect_error(check("\xff\xfe garbage = = ="), "test.toml:1:", "TOML syntax error");
  expect_error(check(""), "test.toml", "'scene.kind' is required");
}

TEST(SceneValidation, SetOverridesAndRejectsUnknownKeys) {
  EXPECT_EQ(check(kSod, {"initial.n_left=800", "physics.kernel=quintic"}), "");
  expect_error(check(kSod, {"physics.kernal=quintic"}), "(--set)", "did you mean 'physics.kernel'");
  expect_error(check(kSod, {"physics.kernel=sinc"}), "(--set)", "expected one of");
  expect_error(check(kSod, {"novalue"}), "--set novalue", "expected KEY=VALUE");
}

TEST(SceneValidation, KeysOfInactivePhysicsAreRejected) {
  // a fixed-h scene has no h iteration: its tolerance would silently do nothing
  const std::string fixed =
      replace(kSod, "gamma = 1.4", "gamma = 1.4\nsmoothing = \"fixed\"\nh = 0.01\nh_tolerance = 1e-5");
  expect_error(check(fixed), "test.toml:15:", "unknown key 'physics.h_tolerance'");
  expect_error(check(replace(kSod, "gamma = 1.4", "gamma = 1.4\nsmoothing = \"fixed\"")), "test.toml",
               "'physics.h' is required");
}

}  // namespace
}  // namespace ksph

namespace ksph {
namespace {

// A scene that sets no physics key runs its kind's method (default_method and
// the kind's own choices, physics/presets.hpp): the scene reader takes every
// default from there (one source), so the CLI and the tests cannot drift.
// A particle file that says which problem it holds runs that problem's method.
TEST(SceneDefaults, ParticleFileTakesTheMethodOfItsSolution) {
  for (const std::string solution : {"none", "shock_tube", "sedov_blast"}) {
    SCOPED_TRACE(solution);
    SceneDoc doc =
        SceneDoc::from_string("[scene]\nkind = \"particles_file\"\ndimension = 3\n[analysis]\nsolution = \"" +
                                  solution + "\"\n[time]\nend = 0.1\n",
                              "file.toml");
    const Scene s = read_scene(doc, "test");
    EXPECT_EQ(s.method_kind, solution);
    const PhysicsOptions d = kind_method(solution, 5.0 / 3.0, 3).options;
    EXPECT_EQ(s.physics.kernel, d.kernel);
    EXPECT_EQ(s.physics.eta, d.eta);
    EXPECT_EQ(s.physics.conductivity, d.conductivity);
    EXPECT_EQ(s.physics.conductivity_switch, d.conductivity_switch);
  }
  EXPECT_NE(kind_method("sedov_blast", 5.0 / 3.0, 3).options.kernel,
            kind_method("none", 5.0 / 3.0, 3).options.kernel);
  EXPECT_NE(kind_method("shock_tube", 5.0 / 3.0, 3).options.conductivity,
            kind_method("none", 5.0 / 3.0, 3).options.conductivity);
}

TEST(SceneDefaults, UnsetKeysAreTheDefaultMethod) {
  for (const std::string kind : {"", "shock_tube", "kelvin_helmholtz", "sedov_blast"})
    for (int dim = 1; dim <= 3; ++dim) {
      SCOPED_TRACE(kind + " " + std::to_string(dim));
      SceneDoc doc = SceneDoc::from_string(
          "[scene]\nkind = \"shock_tube\"\ndimension = " + std::to_string(dim) + "\n[time]\nend = 0.1\n",
          "defaults.toml");
      const PhysicsOptions o = read_physics(doc, dim, false, kind);
      const PhysicsOptions d = kind_method(kind, 5.0 / 3.0, dim).options;
      if (kind.empty()) EXPECT_EQ(d.conductivity_switch, default_method(5.0 / 3.0, dim).conductivity_switch);
      EXPECT_EQ(o.kernel, d.kernel);
      EXPECT_EQ(o.smoothing, d.smoothing);
      EXPECT_EQ(o.eta, d.eta);
      EXPECT_EQ(o.h_tolerance, d.h_tolerance);
      EXPECT_EQ(o.h_max_iterations, d.h_max_iterations);
      EXPECT_EQ(o.formulation, d.formulation);
      EXPECT_EQ(o.gamma, d.gamma);
      EXPECT_EQ(o.viscosity, d.viscosity);
      EXPECT_EQ(o.alpha, d.alpha);
      EXPECT_EQ(o.beta, d.beta);
      EXPECT_EQ(o.viscosity_switch, d.viscosity_switch);
      EXPECT_EQ(o.alpha_min, d.alpha_min);
      EXPECT_EQ(o.alpha_max, d.alpha_max);
      EXPECT_EQ(o.switch_decay, d.switch_decay);
      EXPECT_EQ(o.balsara, d.balsara);
      EXPECT_EQ(o.conductivity, d.conductivity);
      EXPECT_EQ(o.alpha_u, d.alpha_u);
      EXPECT_EQ(o.conductivity_switch, d.conductivity_switch);
      EXPECT_EQ(o.alpha_u_min, d.alpha_u_min);
      EXPECT_EQ(o.beta_u, d.beta_u);
      EXPECT_EQ(o.gradient, d.gradient);
      EXPECT_EQ(o.cfl, d.cfl);
      EXPECT_EQ(o.accel_factor, d.accel_factor);
      EXPECT_EQ(o.fixed_dt, d.fixed_dt);
    }
}

}  // namespace
}  // namespace ksph
