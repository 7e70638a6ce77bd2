#pragma once
// Maps RealActor's attributes (thesis appendix) onto BML 1.0 ones, so the planner sees one model:
// gesture type/hand -> lexeme/mode, head action/rotation -> lexeme, face type="facs" au intensity
// A-E -> faceFacs amount, ra:face / ra:body -> faceLexeme / gesture.
#include "dubravka/realizer/bml_document.hpp"

namespace dubravka::realizer {

// `realactor_element`: the element came from the RealActor namespace (ra:face, ra:body, bm:face).
void normalise_realactor(BehaviourSpec& spec, bool realactor_element);

}  // namespace dubravka::realizer
