namespace clearance::sequencer {}
