#include "libfiber/io/guide_curves_file.hpp"

#include <cmath>

#include "libgeom/core/json_reader.hpp"

namespace gisim::fiber {

GuideCurvesFile read_guide_curves_file(const std::string& path) {
  const nlohmann::json j = core::load_json(path);
  core::JsonReader r(j, path);
  r.choice("format", {"gisim-lm-guide-curves"});
  r.integer("version", 1, 1);
  r.choice("units", {"m"});
  r.text("description", "");
  GuideCurvesFile f;
  f.path = path;
  for (core::JsonReader& cr : r.objects("curves", 2)) {
    GuideCurveSpec spec;
    spec.name = cr.text("name");
    const auto& points = cr.array("control_points", 4);
    for (std::size_t k = 0; k < points.size(); ++k) {
      core::JsonReader pr(points[k], path, cr.path_of("control_points") + "[" + std::to_string(k) + "]");
      ControlPointSpec cp;
      const int given = int(pr.has("plane")) + int(pr.has("arc_fraction")) + int(pr.has("point"));
      if (given != 1)
        throw core::InputError(core::field_message(path, pr.path(), points[k],
                                                   "needs exactly one of \"plane\", \"arc_fraction\", \"point\""));
      if (pr.has("point")) {
        cp.kind = ControlPointSpec::Kind::point;
        cp.point = pr.vector3("point", core::between(-1e3, 1e3, "m"));
      } else {
        if (pr.has("plane")) {
          cp.kind = ControlPointSpec::Kind::plane;
          cp.plane = int(pr.integer("plane", 1, 1000));
        } else {
          cp.kind = ControlPointSpec::Kind::arc_fraction;
          cp.arc_fraction = pr.number("arc_fraction", core::between(0, 1));
        }
        cp.angle = pr.number("angle_deg", core::between(-360, 360, "deg")) * M_PI / 180.0;
      }
      pr.finish();
      spec.control_points.push_back(cp);
    }
    cr.finish();
    f.curves.push_back(std::move(spec));
  }
  r.finish();
  return f;
}

}  // namespace gisim::fiber
