#include <pmorph/named_parameters.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <gtest/gtest.h>

PMORPH_ADD_NAMED_PARAMETER(test_size_t, test_size)
PMORPH_ADD_NAMED_PARAMETER(test_count_t, test_count)

template <typename NP>
double read_size(const NP& np) {
  return CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, pmorph::internal_np::test_size_t{}), -1.0);
}
template <typename NP>
int read_count(const NP& np) {
  return CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, pmorph::internal_np::test_count_t{}), -1);
}

TEST(NamedParameters, CombineWithCgalInBothOrders) {
  auto a = pmorph::parameters::test_size(0.25, CGAL::parameters::number_of_iterations(3));
  EXPECT_DOUBLE_EQ(read_size(a), 0.25);
  EXPECT_EQ(CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(a, CGAL::internal_np::number_of_iterations), 0u), 3u);
  auto b = pmorph::parameters::test_size(0.5).number_of_iterations(7);
  EXPECT_DOUBLE_EQ(read_size(b), 0.5);
  auto c = pmorph::parameters::test_count(4, pmorph::parameters::test_size(2.0));
  EXPECT_EQ(read_count(c), 4);
  EXPECT_DOUBLE_EQ(read_size(c), 2.0);
  EXPECT_DOUBLE_EQ(read_size(CGAL::parameters::default_values()), -1.0);
}
