// Lists typed as text (CLI --landmark-subset, the Resection Projection panel's subsets).
#include <gtest/gtest.h>

#include "util/TextList.h"

using namespace hepatica;

TEST(TextList, KeepsTheNonEmptyPartsWithoutTheirBlanks) {
  EXPECT_EQ(splitList("1, 2,,10"), (std::vector<std::string>{"1", "2", "10"}));
  EXPECT_EQ(splitList(" all ;1,2 ; ", ';'), (std::vector<std::string>{"all", "1,2"}));
  EXPECT_EQ(splitList("left lobe,\tright lobe"), (std::vector<std::string>{"left lobe", "right lobe"}));
  EXPECT_TRUE(splitList(" , ,").empty());
  EXPECT_TRUE(splitList("").empty());
}
