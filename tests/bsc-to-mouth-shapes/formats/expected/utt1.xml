<?xml version="1.0" encoding="utf-8"?>
<rhubarbResult>
  <metadata>
    <soundFile>/data/wav/utt1.wav</soundFile>
    <duration>0.91</duration>
  </metadata>
  <mouthCues>
    <mouthCue start="0.00" end="0.15">X</mouthCue>
    <mouthCue start="0.15" end="0.28">B</mouthCue>
    <mouthCue start="0.28" end="0.40">C</mouthCue>
    <mouthCue start="0.40" end="0.50">E</mouthCue>
    <mouthCue start="0.50" end="0.60">F</mouthCue>
    <mouthCue start="0.60" end="0.68">E</mouthCue>
    <mouthCue start="0.68" end="0.91">X</mouthCue>
  </mouthCues>
</rhubarbResult>
