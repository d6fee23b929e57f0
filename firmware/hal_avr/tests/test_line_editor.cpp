// SPDX-License-Identifier: MIT
// LineEditor: serial command lines from a character stream.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hal_avr/line_editor.h"

using rover::hal::LineEditor;

namespace {
std::vector<std::string> feed(LineEditor* e, const std::string& s, std::vector<bool>* overflowed = nullptr) {
  std::vector<std::string> lines;
  for (char c : s) {
    if (e->push(c)) {
      lines.emplace_back(e->line(), e->length());
      if (overflowed != nullptr) overflowed->push_back(e->overflowed());
    }
  }
  return lines;
}
}  // namespace

TEST(LineEditor, EndsLinesAtCrLfOrCrLf) {
  LineEditor e;
  const auto lines = feed(&e, "mode line\nobserver ekf\r\ntarget 1 2\rshow\n");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "mode line");
  EXPECT_EQ(lines[1], "observer ekf");
  EXPECT_EQ(lines[2], "target 1 2");
  EXPECT_EQ(lines[3], "show");
}

TEST(LineEditor, BackspaceErasesAndEmptyLinesAreLines) {
  LineEditor e;
  const auto lines = feed(&e, "modx\be line\n\n");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "mode line");
  EXPECT_EQ(lines[1], "");
}

TEST(LineEditor, AnOverlongLineIsFlaggedNotCut) {
  LineEditor e;
  std::vector<bool> over;
  const std::string longline(LineEditor::kCapacity + 5, 'x');
  const auto lines = feed(&e, longline + "\nmode line\n", &over);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_TRUE(over[0]);
  EXPECT_EQ(lines[0], "");
  EXPECT_FALSE(over[1]);
  EXPECT_EQ(lines[1], "mode line");
  const std::string longest = "target gps -89.1234567 -179.1234567";
  EXPECT_LE(longest.size(), LineEditor::kCapacity);
}
