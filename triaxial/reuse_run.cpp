#include "triaxial/reuse_run.hpp"

#include <sstream>

#include "core/error.hpp"
#include "triaxial/checkpoint.hpp"
#include "triaxial/compare.hpp"

namespace flexmem::triaxial {

void require_same_case(const std::string& stored_toml, const TriaxialCase& wanted, const std::filesystem::path& dir) {
  const TriaxialCase a = run_identity(parse_triaxial_case(stored_toml, (dir / checkpoint_file_name).string() + ":/record/case"));
  const TriaxialCase b = run_identity(wanted);
  const std::string x = to_toml(a), y = to_toml(b);
  if (x == y) return;
  std::istringstream xs(x), ys(y);
  std::string lx, ly;
  while (std::getline(xs, lx) && std::getline(ys, ly) && lx == ly) {
  }
  auto key = [](const std::string& line) { return line.substr(0, line.find_last_not_of(' ', line.find('#') - 1) + 1); };
  throw Error(dir.string() + " holds a run of another case (there: " + key(lx) + "; asked for: " + key(ly) +
              "); give another --out or remove that folder");
}

TriaxialCase stored_case(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / checkpoint_file_name;
  return parse_triaxial_case(read_triaxial_checkpoint(file).record.case_toml, file.string() + ":/record/case");
}

TriaxialSummary run_or_reuse_triaxial(const TriaxialCase& c, const TriaxialOptions& options) {
  const std::filesystem::path file = options.out_dir / checkpoint_file_name;
  if (!std::filesystem::exists(file)) return run_triaxial(c, options);
  const TriaxialCheckpoint cp = read_triaxial_checkpoint(file);
  if (extends_case(parse_triaxial_case(cp.record.case_toml, file.string() + ":/record/case"), c))
    return extend_triaxial(options.out_dir, c, options);
  require_same_case(cp.record.case_toml, c, options.out_dir);
  if (cp.driver.stage != TriaxialStage::done) return resume_triaxial(options.out_dir, options);
  TriaxialSummary s;
  s.finished = s.reused = true;
  s.stage = stage_name(cp.driver.stage);
  s.steps = cp.dem.step;
  s.run_wall_seconds = cp.driver.wall_seconds;
  const ShearMeasures m = shear_measures(cp.record.history);
  s.final_axial_strain = m.final_axial_strain;
  s.final_q = m.final_q;
  s.peak_q = m.peak_q;
  s.final_volumetric_strain = m.final_volumetric_strain;
  s.consolidated_porosity = cp.driver.consolidated_porosity;
  s.consolidated_coordination = cp.driver.consolidated_coordination;
  return s;
}

}  // namespace flexmem::triaxial
