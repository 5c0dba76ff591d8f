/*=========================================================================
 *
 *  Copyright NumFOCUS
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         http://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *  Unless required by applicable law or agreed to in writing, software
 *  distributed under the License is distributed on an "AS IS" BASIS,
 *  WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
 *  See the License for the specific language governing permissions and
 *  limitations under the License.
 *
 *=========================================================================*/
#ifndef dbmExampleOptions_h
#define dbmExampleOptions_h

// Command-line helpers shared by the examples: value checks, and the boundary-criterion options (section 3.1)
// of RegisterModel and DeformModel.

#include "itkBoundaryPointSearch.h"
#include "itkLeftVentricleModelSource.h"

#include <cmath>
#include <initializer_list>
#include <cstdlib>
#include <iostream>
#include <string>

namespace dbm_example
{
/** Ends the program after a bad option (status 1) without running static destructors: ITK 5.2's thread pool,
 * started by the first filter a program creates, can crash when it is destroyed while its threads are still
 * starting (fixed in later ITK, InsightSoftwareConsortium/ITK#3020), which turned status 1 into a segfault. */
[[noreturn]] inline void
ExitOnBadOption()
{
  std::cout.flush();
  std::cerr.flush();
  std::_Exit(1);
}

/** Exits with a message unless option argv[i] is followed by n values. */
inline void
RequireValues(int argc, char * argv[], int i, int n)
{
  if (i + n >= argc)
  {
    std::cerr << "option " << argv[i] << " needs " << n << " value(s)\n";
    ExitOnBadOption();
  }
}

/** The value of option `option` as a finite number within [minimum, maximum]; exits with a message naming the
 * option and the text otherwise (atof would read "abc" as 0). */
inline double
ParseNumber(const std::string & option, const char * text, double minimum, double maximum)
{
  char *       end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(value) || value < minimum || value > maximum)
  {
    std::cerr << "option " << option << ": '" << text << "' is not a number in [" << minimum << ", " << maximum
              << "]\n";
    ExitOnBadOption();
  }
  return value;
}

/** The value of option `option` as a whole number within [minimum, maximum]. */
inline unsigned int
ParseCount(const std::string & option, const char * text, unsigned int minimum, unsigned int maximum)
{
  const double value = ParseNumber(option, text, minimum, maximum);
  if (value != std::floor(value))
  {
    std::cerr << "option " << option << ": '" << text << "' is not a whole number\n";
    ExitOnBadOption();
  }
  return static_cast<unsigned int>(value);
}

/** The position of `text` among `choices`; exits with a message naming the option and the choices otherwise
 * (an unknown value must not silently become the default). */
inline unsigned int
ParseChoice(const std::string & option, const std::string & text, std::initializer_list<const char *> choices)
{
  unsigned int index = 0;
  for (const char * choice : choices)
  {
    if (text == choice)
    {
      return index;
    }
    ++index;
  }
  std::cerr << "option " << option << ": unknown value '" << text << "' (";
  const char * separator = "";
  for (const char * choice : choices)
  {
    std::cerr << separator << choice;
    separator = ", ";
  }
  std::cerr << ")\n";
  ExitOnBadOption();
}

/** --subdivision's names, in the order of LeftVentricleModelSource::Subdivision's enumerators. */
constexpr const char * SubdivisionNames[] = { "kuhn", "reflected" };
inline itk::LeftVentricleModelSource::SubdivisionType
ParseSubdivision(const std::string & option, const std::string & text)
{
  return static_cast<itk::LeftVentricleModelSource::SubdivisionType>(
    ParseChoice(option, text, { SubdivisionNames[0], SubdivisionNames[1] }));
}
inline const char *
SubdivisionName(itk::LeftVentricleModelSource::SubdivisionType subdivision)
{
  const auto index = static_cast<unsigned int>(subdivision);
  return index < 2 ? SubdivisionNames[index] : "invalid";
}

constexpr const char * BoundaryOptionsHelp =
  "Boundary criterion (section 3.1), for the endocardium and the epicardium:\n"
  "  --modality M          bright (bright-blood MR, default), black (black-blood MR) or spect: sets the\n"
  "                        expected gradient signs (the endocardium rises into bright blood, falls otherwise)\n"
  "  --inside MIN MAX      intensity range of the myocardium (on the model's side of a boundary); default: any\n"
  "  --threshold T         minimum |gradient| along the normal, intensity per mm (default 0)\n"
  "  --extent E            search distance along the normals, mm\n"
  "  --minimum-wall W      the least myocardium (mm) a match leaves before the wall's other side, so that the\n"
  "                        endocardium does not take the outer edge of epicardial fat (default: one\n"
  "                        in-plane pixel when the criteria are measured from a cine study, else none)\n";

/** If argv[i] is a boundary-criterion option, applies it to both surfaces (or the minimum wall), advances i past
 * its values and returns true; exits with a message when values are missing or wrong. */
template <typename TParameters>
bool
ParseBoundaryOption(int argc, char * argv[], int & i, TParameters & endo, TParameters & epi, double & minimumWall)
{
  const std::string option = argv[i];
  const auto        need = [&](int n) { RequireValues(argc, argv, i, n); };
  if (option == "--modality")
  {
    need(1);
    const std::string m = argv[++i];
    if (m != "bright" && m != "black" && m != "spect")
    {
      std::cerr << "unknown modality '" << m << "' (bright, black, spect)\n";
      ExitOnBadOption();
    }
    endo.GradientSign = m == "bright" ? +1 : -1;
    epi.GradientSign = m == "spect" ? -1 : 0;
  }
  else if (option == "--inside")
  {
    need(2);
    endo.InsideMinimum = epi.InsideMinimum = ParseNumber(option, argv[++i], -1e30, 1e30);
    endo.InsideMaximum = epi.InsideMaximum = ParseNumber(option, argv[++i], -1e30, 1e30);
  }
  else if (option == "--threshold")
  {
    need(1);
    endo.GradientThreshold = epi.GradientThreshold = ParseNumber(option, argv[++i], 0.0, 1e30);
  }
  else if (option == "--extent")
  {
    need(1);
    endo.Extent = epi.Extent = ParseNumber(option, argv[++i], 0.1, 200.0);
  }
  else if (option == "--minimum-wall")
  {
    need(1);
    minimumWall = ParseNumber(option, argv[++i], 0.0, 100.0);
  }
  else
  {
    return false;
  }
  return true;
}
} // namespace dbm_example

#endif
