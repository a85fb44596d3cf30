// pmorph: tells a CGAL::Point_set_3 apart from other point ranges (its normals are a run-time property).
#ifndef PMORPH_INTERNAL_IS_POINT_SET_3_H
#define PMORPH_INTERNAL_IS_POINT_SET_3_H

#include <CGAL/Point_set_3.h>

#include <type_traits>

namespace pmorph {
namespace internal {

template <typename T>
struct Is_point_set_3 : std::false_type {};
template <typename P, typename V>
struct Is_point_set_3<CGAL::Point_set_3<P, V>> : std::true_type {};

}  // namespace internal
}  // namespace pmorph

#endif  // PMORPH_INTERNAL_IS_POINT_SET_3_H
