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
#include "itkTemporalMeshTracker.h"

namespace itk
{
std::ostream &
operator<<(std::ostream & out, const TemporalMeshTrackerEnums::RestShapeMode value)
{
  return out << [value] {
    switch (value)
    {
      case TemporalMeshTrackerEnums::RestShapeMode::PreviousFrame:
        return "itk::TemporalMeshTrackerEnums::RestShapeMode::PreviousFrame";
      case TemporalMeshTrackerEnums::RestShapeMode::StartFrame:
        return "itk::TemporalMeshTrackerEnums::RestShapeMode::StartFrame";
      default:
        return "INVALID VALUE FOR itk::TemporalMeshTrackerEnums::RestShapeMode";
    }
  }();
}

std::ostream &
operator<<(std::ostream & out, const TemporalMeshTrackerEnums::Pass value)
{
  return out << [value] {
    switch (value)
    {
      case TemporalMeshTrackerEnums::Pass::StartFrameFit:
        return "itk::TemporalMeshTrackerEnums::Pass::StartFrameFit";
      case TemporalMeshTrackerEnums::Pass::Forward:
        return "itk::TemporalMeshTrackerEnums::Pass::Forward";
      case TemporalMeshTrackerEnums::Pass::Backward:
        return "itk::TemporalMeshTrackerEnums::Pass::Backward";
      default:
        return "INVALID VALUE FOR itk::TemporalMeshTrackerEnums::Pass";
    }
  }();
}
} // namespace itk
