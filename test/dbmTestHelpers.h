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
#ifndef dbmTestHelpers_h
#define dbmTestHelpers_h

// Small fixtures shared by the test files: known meshes and scratch paths.

#include "itkBiomechanicalModel.h"

#include "itksys/SystemTools.hxx"

#include <string>

namespace dbm_test
{
using ModelType = itk::BiomechanicalModel;
using PointType = ModelType::PointType;

/** Unit cube [0,1]^3 (scaled, shifted) split into six positively oriented tetrahedra around the diagonal 0-7
 * (Kuhn subdivision); vertex i is at ((i & 1), (i >> 1) & 1, (i >> 2) & 1). */
inline ModelType::Pointer
MakeCube(double size = 1.0, double shift = 0.0)
{
  std::vector<PointType> points;
  for (unsigned int i = 0; i < 8; ++i)
  {
    PointType p;
    p[0] = shift + size * (i & 1);
    p[1] = shift + size * ((i >> 1) & 1);
    p[2] = shift + size * ((i >> 2) & 1);
    points.push_back(p);
  }
  auto model = ModelType::New();
  model->SetGeometry(
    points, { { 0, 1, 3, 7 }, { 0, 3, 2, 7 }, { 0, 2, 6, 7 }, { 0, 6, 4, 7 }, { 0, 4, 5, 7 }, { 0, 5, 1, 7 } });
  return model;
}

/** A scratch file path in the test's working directory. */
inline std::string
ScratchPath(const std::string & name)
{
  const std::string dir = itksys::SystemTools::GetCurrentWorkingDirectory() + "/dbm-test-output";
  itksys::SystemTools::MakeDirectory(dir);
  return dir + "/" + name;
}

/** Text of an exception thrown by f, or "" when none is thrown. */
template <typename F>
std::string
ExceptionText(F && f)
{
  try
  {
    f();
  }
  catch (const itk::ExceptionObject & e)
  {
    return e.GetDescription();
  }
  return "";
}
} // namespace dbm_test

#endif
