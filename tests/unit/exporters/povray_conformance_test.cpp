// conformance: later
