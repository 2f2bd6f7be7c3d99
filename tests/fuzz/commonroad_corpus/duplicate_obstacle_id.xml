<?xml version="1.0" encoding="UTF-8"?>
<!-- Written for onestack's tests: the older 2018b format. One lane with a speedLimit, bounds
     with different point counts (resampled), a slower car replayed ahead, a goal on a lanelet. -->
<commonRoad timeStepSize="0.1" commonRoadVersion="2018b" author="onestack" affiliation="onestack" source="hand-written" benchmarkID="DEU_Old-1_1_T-1" date="2026-12-15" tags="urban">
  <lanelet id="-5">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>60</x><y>3.5</y></point><point><x>120</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>120</x><y>0</y></point></rightBound>
    <successor ref="6"/>
    <speedLimit>11.11</speedLimit>
  </lanelet>
  <lanelet id="6">
    <leftBound><point><x>120</x><y>3.5</y></point><point><x>220</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>120</x><y>0</y></point><point><x>220</x><y>0</y></point></rightBound>
    <speedLimit>11.11</speedLimit>
  </lanelet>
  <obstacle id="50">
    <role>dynamic</role>
    <type>car</type>
    <shape><rectangle><length>4.5</length><width>1.8</width></rectangle></shape>
    <initialState><position><point><x>40</x><y>1.75</y></point></position><orientation><exact>0</exact></orientation><time><exact>0</exact></time><velocity><exact>5</exact></velocity></initialState>
    <trajectory>
      <state><position><point><x>190</x><y>1.75</y></point></position><orientation><exact>0</exact></orientation><time><exact>300</exact></time><velocity><exact>5</exact></velocity></state>
    </trajectory>
  </obstacle>
  <obstacle id="50">
    <role>static</role>
    <type>constructionZone</type>
    <shape><circle><radius>0.3</radius></circle></shape>
    <initialState><position><point><x>100</x><y>-1.0</y></point></position><orientation><exact>0</exact></orientation><time><exact>0</exact></time></initialState>
  </obstacle>
  <planningProblem id="90">
    <initialState>
      <position><point><x>5</x><y>1.75</y></point></position>
      <velocity><exact>5</exact></velocity>
      <orientation><exact>0</exact></orientation>
      <yawRate><exact>0</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
      <time><exact>0</exact></time>
    </initialState>
    <goalState>
      <position><lanelet ref="6"/></position>
      <time><intervalStart>0</intervalStart><intervalEnd>400</intervalEnd></time>
    </goalState>
  </planningProblem>
</commonRoad>
