// The case reader: what it accepts, what it resolves, and what it refuses (naming the key and the reason).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "mps/core/error.hpp"
#include "mps/io/case.hpp"

namespace mps {
namespace {

namespace fs = std::filesystem;

const std::string minimal = R"(
[particles]
spacing = 0.01
[time]
dt = 1e-3
end = 0.1
[[geometry.wall]]
type = "box"
min = [0.0, 0.0]
max = [0.5, 0.4]
[[geometry.fluid]]
min = [0.0, 0.0]
max = [0.2, 0.2]
[[sensor]]
name = "p"
type = "pressure"
position = [0.1, 0.01]
)";

fs::path write_case(const std::string& text, const std::string& name = "case.toml") {
  const fs::path dir = fs::temp_directory_path() / ("mps_case_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

/// A 2D case from a file.
Case<2> load_2d(const fs::path& file, const std::vector<std::string>& sets) {
  return std::get<Case<2>>(load_case(file, sets));
}

/// The problems reported for a case text (empty when it loads).
std::vector<InputProblem> problems_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_2d(write_case(text), sets);
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

bool has_problem(const std::vector<InputProblem>& problems, const std::string& key,
                 const std::string& words) {
  for (const auto& p : problems)
    if (p.key == key && p.reason.find(words) != std::string::npos) return true;
  return false;
}

std::string dump(const std::vector<InputProblem>& problems) {
  std::string s;
  for (const auto& p : problems) s += p.key + ": " + p.reason + "\n";
  return s;
}

TEST(CaseReader, MinimalCaseLoadsWithDefaults) {
  const Case<2> c = load_2d(write_case(minimal), {});
  EXPECT_EQ(c.name, "case");
  EXPECT_DOUBLE_EQ(c.run.step.spacing, 0.01);
  EXPECT_DOUBLE_EQ(c.run.step.radii.laplacian, 4.0);
  EXPECT_DOUBLE_EQ(c.run.step.source.gamma, 0.01);
  EXPECT_DOUBLE_EQ(c.run.step.solver.tolerance, 1e-8);
  // a case that chooses nothing gets the recommended set-up: P-PND-DF-HG, NPCD, collisions below 0.8 l0
  EXPECT_EQ(c.scheme, "P-PND-DF-HG");
  EXPECT_EQ(c.run.step.free_surface.method, FreeSurfaceMethod::npcd);
  EXPECT_EQ(c.run.step.free_surface.pressure, SurfacePressure::zero);  // the paper's condition
  EXPECT_TRUE(c.run.step.collision.enabled);
  EXPECT_DOUBLE_EQ(c.run.step.collision.distance, 0.8);
  // the speed bound: 3 sqrt(2 g H) over the water's height H = 0.2 m, and the failure limit ten times it
  EXPECT_NEAR(c.run.domain.speed_bound, 3 * std::sqrt(2 * 9.81 * 0.2), 1e-12);
  EXPECT_NEAR(c.run.domain.max_speed, 10 * c.run.domain.speed_bound, 1e-12);
  ASSERT_EQ(c.run.walls.size(), 1u);
  EXPECT_EQ(c.run.walls[0].label(), "geometry.wall[0]");
  EXPECT_EQ(c.particles.count(ParticleKind::fluid), 400);
  EXPECT_GT(c.particles.count(ParticleKind::wall), 0);
  // the resolved case names every default, so that a run can be repeated from case.toml alone
  for (const char* key : {"laplacian_radius", "gamma", "c_s", "alpha", "tolerance", "beta", "pressure",
                          "restitution", "output_interval", "scheme", "speed_bound", "max_speed"})
    EXPECT_NE(c.resolved_toml.find(key), std::string::npos) << key;
  EXPECT_NE(c.resolved_toml.find("pressure = 'zero'"), std::string::npos);
  // and it reads back to the same settings
  const Case<2> again = load_2d(write_case(c.resolved_toml, "resolved.toml"), {});
  EXPECT_EQ(again.resolved_toml, c.resolved_toml);
}

TEST(CaseReader, UnknownKeysAreRefusedWithASuggestion) {
  auto p = problems_of(minimal + "\n[mps]\nlaplacian_radiuss = 4.0\n");
  EXPECT_TRUE(has_problem(p, "mps.laplacian_radiuss", "did you mean 'mps.laplacian_radius'")) << dump(p);
  p = problems_of(minimal + "\n[solver]\nx = 1\n");
  EXPECT_TRUE(has_problem(p, "solver", "unknown key")) << dump(p);
}

TEST(CaseReader, WrongTypesAreRefused) {
  auto p = problems_of(minimal + "\n[fluid]\ndensity = \"water\"\n");
  EXPECT_TRUE(has_problem(p, "fluid.density", "expected a number, got string")) << dump(p);
  p = problems_of(minimal + "\n[collision]\nenabled = 1\n");
  EXPECT_TRUE(has_problem(p, "collision.enabled", "expected true or false")) << dump(p);
  p = problems_of(minimal + "\n[fluid]\ngravity = [0.0, -9.81, 0.0]\n");
  EXPECT_TRUE(has_problem(p, "fluid.gravity", "array of 2 numbers")) << dump(p);
}

TEST(CaseReader, MissingValuesAreRefused) {
  std::string text = minimal;
  text.replace(text.find("spacing = 0.01"), 14, "");
  EXPECT_TRUE(has_problem(problems_of(text), "particles.spacing", "missing (required)"));
  text = minimal;
  text.replace(text.find("dt = 1e-3"), 9, "");
  EXPECT_TRUE(has_problem(problems_of(text), "time.dt", "missing (required)"));
}

TEST(CaseReader, ImpossibleValuesAreRefused) {
  auto with = [](std::string from, std::string to) {
    std::string t = minimal;
    t.replace(t.find(from), from.size(), to);
    return problems_of(t);
  };
  EXPECT_TRUE(has_problem(with("spacing = 0.01", "spacing = 0.0"), "particles.spacing", "greater than 0"));
  EXPECT_TRUE(has_problem(with("spacing = 0.01", "spacing = -0.01"), "particles.spacing", "greater than 0"));
  EXPECT_TRUE(has_problem(with("dt = 1e-3", "dt = -1e-3"), "time.dt", "greater than 0"));
  EXPECT_TRUE(has_problem(with("end = 0.1", "end = 1e-4"), "time.end", "shorter than one time step"));
  EXPECT_TRUE(has_problem(problems_of(minimal + "\n[mps]\ngradient_radius = 0.8\n"), "mps.gradient_radius",
                          "at least 1"));
  EXPECT_TRUE(
      has_problem(problems_of(minimal + "\n[free_surface]\nbeta = 1.5\n"), "free_surface.beta", "at most 1"));
  EXPECT_TRUE(has_problem(problems_of(minimal + "\n[pressure]\nscheme = \"X-PND\"\n"), "pressure.scheme",
                          "is not one of"));
  EXPECT_TRUE(has_problem(problems_of(minimal + "\n[free_surface]\npressure = \"ghost\"\n"),
                          "free_surface.pressure", "is not one of"));
  EXPECT_EQ(load_2d(write_case(minimal + "\n[free_surface]\npressure = \"extrapolated\"\n"), {})
                .run.step.free_surface.pressure,
            SurfacePressure::extrapolated);
  EXPECT_EQ(load_2d(write_case(minimal + "\n[free_surface]\npressure = \"hydrostatic\"\n"), {})
                .run.step.free_surface.pressure,
            SurfacePressure::hydrostatic);
  EXPECT_TRUE(has_problem(with("max = [0.2, 0.2]", "max = [0.2, -0.2]"), "geometry.fluid[0].max",
                          "greater than min"));
}

TEST(CaseReader, FluidOutsideOrInsideTheWallsIsRefused) {
  auto with = [](std::string from, std::string to) {
    std::string t = minimal;
    t.replace(t.find(from), from.size(), to);
    return problems_of(t);
  };
  auto p = with("max = [0.2, 0.2]", "max = [0.8, 0.2]");
  EXPECT_TRUE(has_problem(p, "geometry.fluid[0]", "lies outside the walls")) << dump(p);
  p = with("min = [0.0, 0.0]\nmax = [0.2, 0.2]", "min = [-0.012, 0.0]\nmax = [0.2, 0.2]");
  EXPECT_TRUE(has_problem(p, "geometry.fluid[0]", "overlaps wall geometry.wall[0]")) << dump(p);
}

// particles.jitter: every fluid particle moved by at most the jitter in each direction, the walls not; the
// same seed gives the same start, another seed another
TEST(CaseReader, AJitteredStartMovesTheFluidByAtMostTheJitterAndFollowsItsSeed) {
  const Case<2> still = load_2d(write_case(minimal), {});
  const Case<2> a = load_2d(write_case(minimal), {"particles.jitter=1e-9", "particles.seed=7"});
  const Case<2> b = load_2d(write_case(minimal), {"particles.jitter=1e-9", "particles.seed=7"});
  const Case<2> other = load_2d(write_case(minimal), {"particles.jitter=1e-9", "particles.seed=8"});
  ASSERT_EQ(a.particles.size(), still.particles.size());
  Real largest = 0;
  bool differs = false;
  for (Index i = 0; i < a.particles.size(); ++i) {
    const Vec<2> moved = a.particles.position[i] - still.particles.position[i];
    if (a.particles.kind[i] == ParticleKind::fluid) {
      largest = std::max(largest, moved.cwiseAbs().maxCoeff());
      differs = differs || other.particles.position[i] != a.particles.position[i];
    } else {
      EXPECT_EQ(moved.norm(), 0);
    }
    EXPECT_EQ(a.particles.position[i], b.particles.position[i]);
  }
  EXPECT_GT(largest, 0.5e-9);
  EXPECT_LE(largest, 1e-9);
  EXPECT_TRUE(differs);
}

TEST(CaseReader, EveryProblemIsReportedAtOnce) {
  auto p = problems_of(minimal + "\n[fluid]\ndensity = -1.0\n[mps]\nlaplacian_radius = 0.5\n");
  EXPECT_TRUE(has_problem(p, "fluid.density", "greater than 0"));
  EXPECT_TRUE(has_problem(p, "mps.laplacian_radius", "at least 1"));
}

TEST(CaseReader, OverridesUseTheSameValidation) {
  const Case<2> c =
      load_2d(write_case(minimal), {"time.dt=2e-4", "pressure.scheme=P-PND-DF-HG", "sensor[0].radius=0.03"});
  EXPECT_DOUBLE_EQ(c.run.time.dt, 2e-4);
  EXPECT_EQ(c.run.step.source.density_term, DensityTerm::proposed);
  EXPECT_TRUE(c.run.step.source.divergence_free);
  EXPECT_EQ(c.run.step.gradient.method, GradientMethod::corrected);
  EXPECT_DOUBLE_EQ(std::get<PressureProbe<2>>(c.run.sensors[0].kind).radius, 0.03);
  EXPECT_NE(c.resolved_toml.find("P-PND-DF-HG"), std::string::npos);
  EXPECT_TRUE(has_problem(problems_of(minimal, {"time.dt=-1"}), "time.dt", "greater than 0"));
  EXPECT_TRUE(has_problem(problems_of(minimal, {"time.dtt=1"}), "time.dtt", "did you mean 'time.dt'"));
  EXPECT_TRUE(has_problem(problems_of(minimal, {"time.dt"}), "time.dt", "key=value"));
  EXPECT_TRUE(has_problem(problems_of(minimal, {"sensor[3].radius=1"}), "sensor[3].radius", "no table [3]"));
}

TEST(CaseReader, SchemePartsMustAgreeWithTheSchemeName) {
  const Case<2> c = load_2d(write_case(minimal + "\n[pressure]\nscheme = \"P-PND-DF\"\n"), {});
  EXPECT_EQ(c.run.step.source.density_term, DensityTerm::proposed);
  EXPECT_TRUE(c.run.step.source.divergence_free);
  EXPECT_EQ(c.run.step.gradient.method, GradientMethod::zeroth_order);
  auto p = problems_of(minimal + "\n[pressure]\nscheme = \"P-PND-DF\"\ndivergence_free = false\n");
  EXPECT_TRUE(has_problem(p, "pressure.divergence_free", "contradicts scheme \"P-PND-DF\"")) << dump(p);
  p = problems_of(minimal + "\n[pressure]\nscheme = \"O-PND\"\ngradient = \"corrected\"\n");
  EXPECT_TRUE(has_problem(p, "pressure.gradient", "contradicts")) << dump(p);
  // parts alone name their scheme
  const Case<2> parts = load_2d(
      write_case(
          minimal +
          "\n[pressure]\ndensity_term = \"proposed\"\ndivergence_free = true\ngradient = \"corrected\"\n"),
      {});
  EXPECT_EQ(parts.scheme, "P-PND-DF-HG");
}

TEST(CaseReader, SensorsAreChecked) {
  auto p = problems_of(minimal + "\n[[sensor]]\nname = \"p\"\ntype = \"pressure\"\nposition = [0.1, 0.1]\n");
  EXPECT_TRUE(has_problem(p, "sensor[1].name", "used by another sensor")) << dump(p);
  p = problems_of(minimal + "\n[[sensor]]\nname = \"g\"\ntype = \"water_level\"\nx = 99.0\n");
  EXPECT_TRUE(has_problem(p, "sensor[1].x", "outside the domain")) << dump(p);
  p = problems_of(minimal + "\n[[sensor]]\nname = \"a,b\"\ntype = \"front\"\n");
  EXPECT_TRUE(has_problem(p, "sensor[1].name", "letters, digits")) << dump(p);
  p = problems_of(minimal + "\n[[sensor]]\nname = \"q\"\ntype = \"thermometer\"\n");
  EXPECT_TRUE(has_problem(p, "sensor[1].type", "is not one of")) << dump(p);
}

TEST(CaseReader, WallsHaveNamesAndSpeedLimitsAreChecked) {
  std::string named = minimal;
  named.replace(named.find("type = \"box\""), 12, "name = \"tank\"\ntype = \"box\"");
  const Case<2> c = load_2d(write_case(named + "\n[domain]\nspeed_bound = 3.0\n"), {});
  EXPECT_EQ(c.run.walls[0].label(), "'tank' (geometry.wall[0])");
  EXPECT_DOUBLE_EQ(c.run.domain.speed_bound, 3.0);
  EXPECT_DOUBLE_EQ(c.run.domain.max_speed, 30.0);
  auto p = problems_of(named +
                       "\n[[geometry.wall]]\nname = \"tank\"\ntype = \"polyline\"\npoints = [[0.6, 0.0], "
                       "[0.6, 0.4]]\n");
  EXPECT_TRUE(has_problem(p, "geometry.wall[1].name", "used by another wall")) << dump(p);
  p = problems_of(minimal + "\n[domain]\nspeed_bound = 3.0\nmax_speed = 2.0\n");
  EXPECT_TRUE(has_problem(p, "domain.max_speed", "at least domain.speed_bound")) << dump(p);
  p = problems_of(minimal + "\n[domain]\nspeed_bound = -1.0\n");
  EXPECT_TRUE(has_problem(p, "domain.speed_bound", "greater than 0")) << dump(p);
}

TEST(CaseReader, AClosedBoxHoldsItsFluidWithItsLayersOutside) {
  std::string closed = minimal;
  closed.replace(closed.find("max = [0.5, 0.4]"), 16, "max = [0.5, 0.4]\nopen_top = false");
  const Case<2> c = load_2d(write_case(closed), {});
  EXPECT_EQ(c.particles.count(ParticleKind::fluid), 400);
  for (Index i = 0; i < c.particles.size(); ++i) {
    if (c.particles.kind[i] == ParticleKind::fluid) continue;
    const Vec<2> x = c.particles.position[i];
    EXPECT_TRUE(x[0] < 0 || x[0] > 0.5 || x[1] < 0 || x[1] > 0.4)
        << "wall particle inside the box at " << x.transpose();
  }
}

TEST(CaseReader, SyntaxErrorsNameTheLine) {
  auto p = problems_of("[particles]\nspacing = = 0.01\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].reason.find("line 2"), std::string::npos) << dump(p);
}

}  // namespace
}  // namespace mps

namespace mps {
namespace {

/// Inputs the fuzzer (tools/fuzz) found crashing the reader, reduced: each must be refused with its key.
TEST(CaseReaderFuzzFindings, AWallWithoutPointsIsRefusedNotDereferenced) {
  const std::string wall = "\n[[geometry.wall]]\nname = \"w\"\ntype = \"polyline\"\n";
  const std::string cases[] = {
      // a wall force about the foot of a wall whose points are missing
      minimal + wall + "[[sensor]]\nname = \"f\"\ntype = \"wall_force\"\nwall = \"w\"\ncomponent = \"fx\"\n",
      // a flap's hinge checked against a wall whose points are missing
      minimal + wall +
          "[geometry.wall.motion]\ntype = \"rotation\"\nhinge = [0.0, 0.0]\nlaw = \"sine\"\namplitude = 5.0\n"
          "period = 1.0\n",
  };
  for (const auto& text : cases) {
    try {
      load_case_text(text, "/nonexistent/case.toml", {});
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("geometry.wall[1].points"), std::string::npos) << e.what();
    }
  }
}

TEST(CaseReaderFuzzFindings, ASpacingFarTooFineIsRefusedBeforeAnyParticleIsMade) {
  try {
    load_case_text(minimal, "/nonexistent/case.toml", {"particles.spacing=1e-7"});
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("particles.spacing: l0 = 1e-07 m gives about"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mps
