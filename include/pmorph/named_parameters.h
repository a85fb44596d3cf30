// pmorph: named parameters of pmorph's own, alongside CGAL's.
//
// CGAL's list of chainable names (`.point_map(pm).normal_map(nm)`) is closed, so pmorph's options are free
// functions in `pmorph::parameters`. Each takes an optional base, which may be any CGAL named-parameter
// object, so both families combine in either order:
//
//     auto np = pmorph::parameters::spacing(0.01, CGAL::parameters::point_map(pm).normal_map(nm));
//     auto np2 = pmorph::parameters::spacing(0.01).point_map(pm);   // CGAL members chain onto ours
//
// A feature header declares its own names with PMORPH_ADD_NAMED_PARAMETER(tag, function) next to the code
// that reads them with `CGAL::parameters::get_parameter(np, pmorph::internal_np::tag{})`.
#ifndef PMORPH_NAMED_PARAMETERS_H
#define PMORPH_NAMED_PARAMETERS_H

#include <CGAL/Named_function_parameters.h>

#define PMORPH_ADD_NAMED_PARAMETER(TAG, FUNCTION)                                                      \
  namespace pmorph {                                                                                   \
  namespace internal_np {                                                                              \
  enum TAG { TAG##_value }; /* NOLINT(bugprone-macro-parentheses): a name, not an expression */        \
  }                                                                                                    \
  namespace parameters {                                                                               \
  template <typename T>                                                                                \
  CGAL::Named_function_parameters<T, internal_np::TAG> FUNCTION(const T& value) {                      \
    return CGAL::Named_function_parameters<T, internal_np::TAG>(value);                                \
  }                                                                                                    \
  template <typename T, typename T2, typename Tag2, typename Base2>                                    \
  CGAL::Named_function_parameters<T, internal_np::TAG, CGAL::Named_function_parameters<T2, Tag2, Base2>> \
  FUNCTION(const T& value, const CGAL::Named_function_parameters<T2, Tag2, Base2>& base) {             \
    return CGAL::Named_function_parameters<T, internal_np::TAG,                                        \
                                           CGAL::Named_function_parameters<T2, Tag2, Base2>>(value, base); \
  }                                                                                                    \
  }                                                                                                    \
  }

#endif  // PMORPH_NAMED_PARAMETERS_H
