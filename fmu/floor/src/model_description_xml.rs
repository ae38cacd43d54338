//! The floor FMU's `modelDescription.xml` (the C host reads the GUID, the model
//! identifier and the value references from it), written from [`crate::echo::VARIABLES`].

use crate::echo::VARIABLES;
use model_description::{Causality, Type, Variability};

/// Model name and identifier: the library is `binaries/linux64/Floor.so`.
pub const MODEL_IDENTIFIER: &str = "Floor";

/// The GUID: RegenBlend's scheme (a hash of the document written with a placeholder).
pub fn guid() -> String {
    model_description::xml::guid_of(&document(model_description::xml::GUID_PLACEHOLDER))
}

/// The complete document.
pub fn model_description_xml() -> String {
    document(&guid())
}

fn document(guid: &str) -> String {
    let mut variables = String::new();
    let mut outputs = String::new();
    for (k, v) in VARIABLES.iter().enumerate() {
        let causality = match v.causality {
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Independent => "independent",
            Causality::Parameter => "parameter",
            Causality::Local => "local",
        };
        let variability = match v.variability {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        };
        let Type::Real { unit, .. } = v.ty else {
            unreachable!("the floor FMU has Real variables only")
        };
        let start = if v.causality == Causality::Input {
            " start=\"0\""
        } else {
            ""
        };
        let initial = if v.causality == Causality::Output {
            " initial=\"calculated\""
        } else {
            ""
        };
        variables.push_str(&format!(
            "    <!-- index {} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{}\" \
             causality=\"{causality}\" variability=\"{variability}\"{initial} \
             description=\"{}\">\n      <Real unit=\"{unit}\"{start}/>\n    </ScalarVariable>\n",
            k + 1,
            v.name,
            v.vr,
            v.description
        ));
        if v.causality == Causality::Output {
            let deps: Vec<String> = v
                .depends_on
                .iter()
                .map(|d| {
                    let i = VARIABLES.iter().position(|x| x.name == *d).expect("input");
                    (i + 1).to_string()
                })
                .collect();
            outputs.push_str(&format!(
                "      <Unknown index=\"{}\" dependencies=\"{}\"/>\n",
                k + 1,
                deps.join(" ")
            ));
        }
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <fmiModelDescription fmiVersion=\"2.0\" modelName=\"{MODEL_IDENTIFIER}\" \
         guid=\"{guid}\" description=\"Benchmark floor: outputs are copies of the inputs\" \
         generationTool=\"regenblend-fmu-floor\" variableNamingConvention=\"structured\" \
         numberOfEventIndicators=\"0\">\n\
         \x20 <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" needsExecutionTool=\"false\" \
         canHandleVariableCommunicationStepSize=\"true\" canGetAndSetFMUstate=\"true\" \
         canSerializeFMUstate=\"true\" canNotUseMemoryManagementFunctions=\"true\"/>\n\
         \x20 <UnitDefinitions>\n    <Unit name=\"1\"/>\n    <Unit name=\"N\"/>\n    \
         <Unit name=\"m/s\"/>\n    <Unit name=\"s\"/>\n  </UnitDefinitions>\n\
         \x20 <ModelVariables>\n{variables}  </ModelVariables>\n\
         \x20 <ModelStructure>\n    <Outputs>\n{outputs}    </Outputs>\n  </ModelStructure>\n\
         </fmiModelDescription>\n"
    )
}
