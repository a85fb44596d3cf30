// pmorph: model names and the factory of point set surfaces.
#include <pmorph/error.h>
#include <pmorph/pss/apss.h>
#include <pmorph/pss/imls.h>
#include <pmorph/pss/point_set_surface.h>
#include <pmorph/pss/rimls.h>
#include <pmorph/pss/spss.h>

#include <utility>

namespace pmorph {

std::string to_string(Surface_kind kind) {
  switch (kind) {
    case Surface_kind::spss: return "spss";
    case Surface_kind::apss: return "apss";
    case Surface_kind::rimls: return "rimls";
    case Surface_kind::imls: return "imls";
  }
  return "unknown";
}

Surface_kind surface_kind_from_string(const std::string& name, const std::string& parameter) {
  for (Surface_kind k : {Surface_kind::spss, Surface_kind::apss, Surface_kind::rimls, Surface_kind::imls})
    if (name == to_string(k)) return k;
  throw Parameter_error(parameter + ": unknown point set surface '" + name + "' (spss, apss, rimls or imls)");
}

std::unique_ptr<Point_set_surface> make_point_set_surface(Surface_kind kind, Oriented_point_cloud cloud,
                                                          const Pss_parameters& parameters) {
  switch (kind) {
    case Surface_kind::spss: return std::make_unique<Spss_surface>(std::move(cloud), parameters);
    case Surface_kind::apss: return std::make_unique<Apss_surface>(std::move(cloud), parameters);
    case Surface_kind::rimls: return std::make_unique<Rimls_surface>(std::move(cloud), parameters);
    case Surface_kind::imls: return std::make_unique<Imls_surface>(std::move(cloud), parameters);
  }
  throw Parameter_error("surface: unknown point set surface kind");
}

}  // namespace pmorph
