<?BML version="1.0"?>
<!-- The thesis's example of speech, gesture and nod alignment (section 3.2.1): the beat's stroke falls on
     "doing", the nod's stroke on the gesture's start. -->
<act>
<bml id="bml2">
  <gesture id="g1" stroke="s1:tm" type="beat"
  hand="right" handlocation="outward:center;near"/>
  <speech id="s1">
    <text> Trust me, I know what I'm <sync id="tm"/>
doing. </text>
  </speech>
  <head id="h1" stroke="g1:start" action="rotation"
  rotation="nod" amount="1"/>
</bml>
</act>
