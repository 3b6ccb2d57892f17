"""Drake LeafSystems of the controller (thin wrappers over :mod:`drake_admittance.core`)."""

from drake_admittance.systems._common import InvalidInputError, NonFiniteInputError
from drake_admittance.systems.admittance_model import AdmittanceModel
from drake_admittance.systems.ee_sensor import EndEffectorSensor
from drake_admittance.systems.energy_tank import EnergyTank
from drake_admittance.systems.heuristic_detector import HeuristicDetector
from drake_admittance.systems.human_arm import HumanArm
from drake_admittance.systems.oscillation_detector import OscillationDetector
from drake_admittance.systems.parameter_adapter import ParameterAdapter
from drake_admittance.systems.passivity_monitor import PassivityMonitor
from drake_admittance.systems.robust_adapter import RobustAdapter
from drake_admittance.systems.stability_observer import StabilityObserver

__all__ = [
    "AdmittanceModel",
    "EndEffectorSensor",
    "EnergyTank",
    "HeuristicDetector",
    "HumanArm",
    "InvalidInputError",
    "NonFiniteInputError",
    "OscillationDetector",
    "ParameterAdapter",
    "PassivityMonitor",
    "RobustAdapter",
    "StabilityObserver",
]
