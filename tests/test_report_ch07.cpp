// Chapter 07's report section measures Veach's plates per light strip (tools/report_ch07.py): a
// fixture of a 4 x 2 image, whose reference CSV has one plate pixel over each light (x = -3, -1,
// 1, 3) and four floor pixels, and runs whose linear images are off by known amounts, checks the
// strips (by the world x of the point seen, edges at -2.5, 0, 2.5), MSE and relMSE (epsilon 0.01,
// as common/image/metrics.hpp) per strip, on the plates and over the image, the reference's own error
// from its std_error, the flag where that error exceeds a quarter of the compared one (in RMSE),
// the seeds of a run found by name, and the mean and sd over them of errors and of the efficiency
// 1 / (error x seconds) of the equal-time runs, with the reference's own error removed.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

constexpr const char* kFixture = R"PY(
import math, os, struct, sys
sys.path.insert(0, os.path.join(sys.argv[1], "tools"))
import report_ch07 as r7
import showcase
out = sys.argv[2]
W, H = 4, 2

def write_pfm(path, rows):  # rows top to bottom of channel values (grey)
    with open(path, "wb") as f:
        f.write(b"PF\n%d %d\n-1\n" % (W, H))
        for row in reversed(rows):
            for v in row:
                f.write(struct.pack("<3f", v, v, v))

# Reference: plates (row 0) of radiance 1 at x = -3, -1, 1, 3; floor (row 1) of 0.1; std_error 0.01,
# 0.3 on the last pixel of row 1 (a noisy reference there), which sees an emitter.
ref_csv = os.path.join(out, "veach_reference.csv")
with open(ref_csv, "w") as f:
    f.write("px,py,distance,mean,std_dev,std_error,emitter,glossy,x\n")
    for px, x in enumerate((-3.0, -1.0, 1.0, 3.0)):
        f.write(f"{px},0,1,1.0,0.1,0.01,0,1,{x}\n")
    for px in range(W):
        f.write(f"{px},1,1,0.1,0.1,{0.3 if px == 3 else 0.01},{int(px == 3)},0,{px - 1.5}\n")

ref = r7.csv_arrays(r7.read_pixels(ref_csv))
sets = r7.pixel_sets(ref)
check = []
def near(a, b, what):
    if not (a is not None and abs(a - b) <= 1e-5 * abs(b)):  # the images are float
        check.append(f"{what}: {a} != {b}")

for name, n in (("image", 8), ("plates", 4), ("strip0", 1), ("strip1", 1), ("strip2", 1), ("strip3", 1),
                ("diffuse", 3)):
    near(int(sets[name].sum()), n, f"pixels of {name}")
for x, s in ((-2.6, 0), (-2.5, 1), (-0.1, 1), (0.0, 2), (2.49, 2), (2.5, 3)):
    near(r7.strip_of(x), s, f"strip of x = {x}")

# Seed 1 off by d_k on the plates and 0.05 on the floor; seed 2 by 2 d_k and 0.1.
d = (0.1, 0.2, 0.3, 0.4)
runs = []
for seed, k in ((1, 1), (2, 2)):
    for prefix, seconds in (("veach", 0.5), ("veach_time", 2.0)):
        name = f"{prefix}_u_light" + ("" if seed == 1 else f"_seed{seed}")
        pfm = os.path.join(out, name + ".pfm")
        write_pfm(pfm, [[1 + k * v for v in d], [0.1 + k * 0.05] * W])
        runs.append(showcase.RunResult(name, "scenes/veach_mis.pov", images=[pfm],
                                       stats={"spp": 16, "seconds": seconds,
                                              "strategy": {"light_samples": 2, "bsdf_samples": 0}}))
# A run whose name only starts like another's is not one of its seeds.
runs.append(showcase.RunResult("veach_u_light1", "scenes/veach_mis.pov", images=[], stats={}))
by_name = {run.name: run for run in runs}
near(len(r7.seed_runs(by_name, "veach_u_light")), 2, "seeds of veach_u_light")

got = r7.run_means(by_name["veach_u_light"], out)
for s in range(4):
    mse, rel = r7.errors(got, ref, sets[f"strip{s}"])
    near(mse, d[s] ** 2, f"MSE strip {s}")
    near(rel, d[s] ** 2 / 1.01, f"relMSE strip {s}")
mse, rel = r7.errors(got, ref, sets["plates"])
near(mse, sum(v * v for v in d) / 4, "MSE plates")
mse, rel = r7.errors(got, ref, sets["image"])
near(mse, (sum(v * v for v in d) + 4 * 0.05 ** 2) / 8, "MSE image")
near(rel, (sum(v * v / 1.01 for v in d) + 4 * 0.05 ** 2 / 0.02) / 8, "relMSE image")
ref_mse, ref_rel = r7.reference_errors(ref, sets["plates"])
near(ref_mse, 1e-4, "reference MSE plates")
near(ref_rel, 1e-4 / 1.01, "reference relMSE plates")
ref_mse, _ = r7.reference_errors(ref, sets["image"])
near(ref_mse, (7 * 1e-4 + 0.09) / 8, "reference MSE image")

# The flag: reference RMSE > a quarter of the error's.
if "!" not in r7.flagged("x", 0.01, 0.0007):  # sqrt(0.0007) = 0.026 > 0.025
    check.append("a reference error above a quarter is not flagged")
if "!" in r7.flagged("x", 0.01, 0.0006):  # 0.0245 < 0.025
    check.append("a reference error below a quarter is flagged")

# The reference's own error is removed from the efficiencies (here a made-up MSE of 0.01).
near(r7.corrected(0.01, 0.004), 0.006, "corrected MSE")
if r7.corrected(0.003, 0.004) is not None:
    check.append("an error below the reference's own is not None once corrected")
m = r7.veach_measures(by_name, out, ref, sets, (0.01, 0.0))[("uniform", "light")]
mse2 = [k * k * d[1] ** 2 for k in (1, 2)]  # strip 1: d = 0.2, doubled in seed 2
near(m["mse"]["strip1"][0], sum(mse2) / 2, "mean MSE strip 1 over the seeds")
near(m["mse"]["strip1"][1], abs(mse2[1] - mse2[0]) / math.sqrt(2), "sd of MSE strip 1 over the seeds")
plates = [k * k * sum(v * v for v in d) / 4 for k in (1, 2)]
effs = [1 / ((p - 0.01) * 2.0) for p in plates]
near(m["eff_mse"][0], sum(effs) / 2, "mean efficiency 1/(MSE s) of the equal-time runs")
near(m["samples"], 32, "direct-light samples per pixel")
print("\n".join(check) if check else "ok")
sys.exit(1 if check else 0)
)PY";

std::string python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

}  // namespace

TEST_CASE(
    "the ch07 report measures Veach's plates per light strip against the reference's own error",
    "[report][unit][ch07]") {
  const fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / "report_ch07";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "fixture.py") << kFixture;
  const fs::path log = dir / "fixture.log";
  const int raw =
      std::system((python() + " '" + (dir / "fixture.py").string() + "' '" + RIS_SOURCE_DIR +
                   "' '" + dir.string() + "' > '" + log.string() + "' 2>&1")
                      .c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  INFO(text.str());
  REQUIRE(raw != -1);
  REQUIRE(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 0);
  CHECK(text.str().find("ok") != std::string::npos);
}
